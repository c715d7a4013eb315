//! The simulators a study can drive, behind one small object-safe trait.
//!
//! A study holds its base case as a [`serde_json::Value`]. For each run it clones that value,
//! overrides the parameters by path, and hands it to [`Simulator::run`], which deserialises
//! the typed case (straight from the `&Value`, no text round trip), validates it, runs it and
//! returns the serialised summary (the content of summary.json). One dynamic call per run.
//! Relative file paths in a case (a sounding file) are resolved against the simulator's base
//! folder ([`TypedSim::with_base_dir`]): the case file's folder, or the study file's for an
//! inline base case. A summary holding a non-finite number fails its run, naming the key
//! ([`crate::finite`]), instead of turning into a `null`.
//!
//! # Errors
//! The validation and run functions of a [`TypedSim`] return a [`SimFailure`]: the
//! simulator's own error, boxed. `TypedSim<C>` is generic over the case type and each
//! simulator has its own error type (ParSim's and TumSim's `SimError`, edl-core's
//! `CaseError`, a test simulator's `String`); a boxed `dyn Error` keeps the adapter one type
//! per case without a type parameter per error, and [`RunFailure`] is built from it (its
//! message is what runs.csv records, so a run read back from a shard is the same value).

use std::fmt;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

use edl_atmos::SoundingCache;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// A simulator's validation or run error, boxed (see the module docs for why).
pub type SimFailure = Box<dyn std::error::Error + Send + Sync>;

/// Why a run produced no summary.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RunFailure {
    /// The overridden case does not deserialise or does not validate (e.g. a drawn negative mass).
    Invalid(String),
    /// The simulation started and failed (integration error, no landing, ...).
    Failed(String),
}

impl RunFailure {
    /// The failure of a case that does not validate, from the simulator's error.
    pub fn invalid(e: &(dyn std::error::Error + Send + Sync)) -> Self {
        RunFailure::Invalid(e.to_string())
    }

    /// The failure of a run that started, from the simulator's error.
    pub fn failed(e: &(dyn std::error::Error + Send + Sync)) -> Self {
        RunFailure::Failed(e.to_string())
    }

    /// The status word written in runs.csv: `invalid` or `failed`.
    pub fn status(&self) -> &'static str {
        match self {
            RunFailure::Invalid(_) => "invalid",
            RunFailure::Failed(_) => "failed",
        }
    }

    /// The message.
    pub fn message(&self) -> &str {
        match self {
            RunFailure::Invalid(m) | RunFailure::Failed(m) => m,
        }
    }
}

/// A simulator seen through JSON values.
pub trait Simulator: Send + Sync + fmt::Debug {
    /// Short name (`parsim`, `tumsim`).
    fn name(&self) -> &'static str;
    /// Deserialises and validates a case without running it.
    fn check(&self, case: &Value) -> Result<(), RunFailure>;
    /// Deserialises, validates and runs a case; returns its summary as a JSON value.
    fn run(&self, case: &Value) -> Result<Value, RunFailure>;
    /// Like [`Simulator::check`], and also reads and checks the files the case names (a
    /// sounding): what a study does once for each string a `Choice` can write into the case.
    /// The default is [`Simulator::check`] (for simulators whose cases name no files).
    fn check_files(&self, case: &Value) -> Result<(), RunFailure> {
        self.check(case)
    }
    /// Deserialises, validates and runs a case; calls `f(name, value, is_check)` for each
    /// metric of its summary (those of [`crate::metrics::visit`] on [`Simulator::run`]'s
    /// value, in any order) and returns the summary's number of warnings. The default goes
    /// through that value; a simulator with a typed summary walks it directly
    /// ([`TypedSim::with_metrics`]).
    fn run_metrics(
        &self,
        case: &Value,
        f: &mut dyn FnMut(&str, f64, bool),
    ) -> Result<usize, RunFailure> {
        let summary = self.run(case)?;
        crate::metrics::visit(&summary, f);
        Ok(warning_count(&summary))
    }
}

/// The number of warnings of a summary value (its top-level `warnings` array).
pub fn warning_count(summary: &Value) -> usize {
    summary
        .get("warnings")
        .and_then(Value::as_array)
        .map_or(0, Vec::len)
}

/// How a [`TypedSim`] runs a typed case.
enum RunFn<C> {
    /// Without a folder (e.g. the toy).
    Plain(fn(&C) -> Result<Value, SimFailure>),
    /// With the folder relative file paths in the case are resolved against, and the
    /// simulator's sounding cache (files parsed once for all runs).
    InDir(fn(&C, Option<&Path>, &SoundingCache) -> Result<Value, SimFailure>),
}

impl<C> Clone for RunFn<C> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<C> Copy for RunFn<C> {}

/// A run whose summary's metrics go to a visitor ([`Simulator::run_metrics`]): the case, the
/// folder, the sounding cache and the visitor; returns the summary's number of warnings.
type MetricsFn<C> = fn(
    &C,
    Option<&Path>,
    &SoundingCache,
    &mut dyn FnMut(&str, f64, bool),
) -> Result<usize, SimFailure>;

/// A case's validation with its files read, relative paths against a folder.
type ValidateIn<C> = fn(&C, Option<&Path>) -> Result<(), SimFailure>;

/// A case's validation without its files.
type Validate<C> = fn(&C) -> Result<(), SimFailure>;

/// Adapter from a typed case and two functions to [`Simulator`].
pub struct TypedSim<C> {
    name: &'static str,
    validate: Validate<C>,
    /// The validation with files read, against the base folder (None: `validate`).
    validate_in: Option<ValidateIn<C>>,
    run: RunFn<C>,
    /// The run with its metrics walked from the typed summary (None: through `run`'s value).
    metrics: Option<MetricsFn<C>>,
    base_dir: Option<PathBuf>,
    /// The sounding files of all runs through this simulator, parsed once.
    soundings: SoundingCache,
    _case: PhantomData<fn() -> C>,
}

impl<C> fmt::Debug for TypedSim<C> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("TypedSim")
            .field("name", &self.name)
            .field("base_dir", &self.base_dir)
            .finish()
    }
}

impl<C> TypedSim<C> {
    /// A simulator named `name` with the case type's validation and run functions.
    pub fn new(
        name: &'static str,
        validate: Validate<C>,
        run: fn(&C) -> Result<Value, SimFailure>,
    ) -> Self {
        Self {
            name,
            validate,
            validate_in: None,
            run: RunFn::Plain(run),
            metrics: None,
            base_dir: None,
            soundings: SoundingCache::new(),
            _case: PhantomData,
        }
    }

    /// A simulator whose run function also takes the folder that relative file paths in the
    /// case (a sounding file) are resolved against (the one set by [`TypedSim::with_base_dir`];
    /// None: the working directory) and the simulator's sounding cache: each file is parsed once
    /// for all the runs of a study (the runs do not change the files;
    /// [`Simulator::check_files`] reads them before the first run).
    pub fn new_in(
        name: &'static str,
        validate: Validate<C>,
        run: fn(&C, Option<&Path>, &SoundingCache) -> Result<Value, SimFailure>,
    ) -> Self {
        Self {
            name,
            validate,
            validate_in: None,
            run: RunFn::InDir(run),
            metrics: None,
            base_dir: None,
            soundings: SoundingCache::new(),
            _case: PhantomData,
        }
    }

    /// The same simulator checking the files a case names with `validate_in` (the case's
    /// validation with its files read, relative paths against the base folder), for
    /// [`Simulator::check_files`].
    pub fn with_file_check(mut self, validate_in: ValidateIn<C>) -> Self {
        self.validate_in = Some(validate_in);
        self
    }

    /// The same simulator running a study's cases with `metrics` (the run with its summary's
    /// metrics walked from the typed summary, [`crate::metric_walk`]), for
    /// [`Simulator::run_metrics`]: the same metrics as `run`'s value, without building it.
    pub fn with_metrics(mut self, metrics: MetricsFn<C>) -> Self {
        self.metrics = Some(metrics);
        self
    }

    /// The same simulator resolving relative paths in the case against `dir` (the folder of
    /// the case file, or of the study file for an inline case).
    pub fn with_base_dir(mut self, dir: Option<&Path>) -> Self {
        self.base_dir = dir.map(Path::to_path_buf);
        self
    }

    /// The folder relative paths in the case are resolved against (None: the working
    /// directory).
    pub fn base_dir(&self) -> Option<&Path> {
        self.base_dir.as_deref()
    }
}

impl<C: DeserializeOwned> TypedSim<C> {
    fn typed(&self, case: &Value) -> Result<C, RunFailure> {
        let typed = C::deserialize(case)
            .map_err(|e| RunFailure::Invalid(format!("the case does not deserialise: {e}")))?;
        (self.validate)(&typed).map_err(|e| RunFailure::invalid(&*e))?;
        Ok(typed)
    }
}

impl<C: DeserializeOwned> Simulator for TypedSim<C> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn check(&self, case: &Value) -> Result<(), RunFailure> {
        self.typed(case).map(|_| ())
    }

    fn check_files(&self, case: &Value) -> Result<(), RunFailure> {
        let typed = self.typed(case)?;
        match self.validate_in {
            Some(validate_in) => {
                validate_in(&typed, self.base_dir.as_deref()).map_err(|e| RunFailure::invalid(&*e))
            }
            None => Ok(()),
        }
    }

    fn run(&self, case: &Value) -> Result<Value, RunFailure> {
        let typed = self.typed(case)?;
        match self.run {
            RunFn::Plain(run) => run(&typed),
            RunFn::InDir(run) => run(&typed, self.base_dir.as_deref(), &self.soundings),
        }
        .map_err(|e| RunFailure::failed(&*e))
    }

    fn run_metrics(
        &self,
        case: &Value,
        f: &mut dyn FnMut(&str, f64, bool),
    ) -> Result<usize, RunFailure> {
        let Some(metrics) = self.metrics else {
            let summary = self.run(case)?;
            crate::metrics::visit(&summary, f);
            return Ok(warning_count(&summary));
        };
        let typed = self.typed(case)?;
        metrics(&typed, self.base_dir.as_deref(), &self.soundings, f)
            .map_err(|e| RunFailure::failed(&*e))
    }
}

/// The ParSim simulator (relative paths against the working directory; see
/// [`TypedSim::with_base_dir`]). A run computes only the summary
/// ([`edl_parsim::run_summary_shared`]: the same summary as a full run, without the
/// trajectory; sounding files parsed once for all runs).
pub fn parsim() -> TypedSim<edl_parsim::ParSimCase> {
    TypedSim::<edl_parsim::ParSimCase>::new_in(
        "parsim",
        |c| Ok(c.validate()?),
        |c, dir, soundings| {
            let summary = edl_parsim::run_summary_shared(c, dir, soundings)?;
            summary_value(&summary)
        },
    )
    .with_metrics(|c, dir, soundings, f| {
        let summary = edl_parsim::run_summary_shared(c, dir, soundings)?;
        summary_metrics(&summary, f)
    })
    .with_file_check(|c, dir| Ok(c.validate_in(dir)?))
}

/// The TumSim simulator (relative paths against the working directory; see
/// [`TypedSim::with_base_dir`]; sounding files parsed once for all runs).
pub fn tumsim() -> TypedSim<edl_tumsim::TumSimCase> {
    TypedSim::<edl_tumsim::TumSimCase>::new_in(
        "tumsim",
        |c| Ok(c.validate()?),
        |c, dir, soundings| {
            let out = edl_tumsim::run_shared(c, dir, soundings)?;
            summary_value(out.summary())
        },
    )
    .with_metrics(|c, dir, soundings, f| {
        let out = edl_tumsim::run_shared(c, dir, soundings)?;
        summary_metrics(out.summary(), f)
    })
    .with_file_check(|c, dir| Ok(c.validate_in(dir)?))
}

/// The flight simulator (edl-flight: TumSim's free fall handed over to ParSim's canopies;
/// relative paths against the working directory, see [`TypedSim::with_base_dir`]; sounding
/// files parsed once for all runs).
pub fn flight() -> TypedSim<edl_flight::FlightCase> {
    TypedSim::<edl_flight::FlightCase>::new_in(
        "flight",
        |c| Ok(c.validate()?),
        |c, dir, soundings| {
            let out = edl_flight::run_shared(c, dir, soundings)?;
            summary_value(out.summary())
        },
    )
    .with_metrics(|c, dir, soundings, f| {
        let out = edl_flight::run_shared(c, dir, soundings)?;
        summary_metrics(out.summary(), f)
    })
    .with_file_check(|c, dir| Ok(c.validate_in(dir)?))
}

/// A run's summary as a JSON value, refused if it holds a non-finite number.
fn summary_value<S: serde::Serialize>(summary: &S) -> Result<Value, SimFailure> {
    crate::finite::to_value(summary).map_err(|e| format!("the summary: {e}").into())
}

/// A run's summary's metrics to `f` and its number of warnings ([`crate::metric_walk`]),
/// refused as [`summary_value`] refuses it.
fn summary_metrics<S: serde::Serialize>(
    summary: &S,
    f: &mut dyn FnMut(&str, f64, bool),
) -> Result<usize, SimFailure> {
    crate::finite::check(summary).map_err(|e| format!("the summary: {e}"))?;
    crate::metric_walk::visit_serialize(summary, f).map_err(|e| format!("the summary: {e}").into())
}

pub mod toy {
    //! A closed-form stand-in simulator, for tests and for measuring the study machinery's
    //! own cost (it runs in well under a microsecond, so a study of it is all overhead).
    //!
    //! Steady descent under a canopy: terminal speed v = √(2 m g / (ρ C_D S)), with ρ = 1.225
    //! kg/m³ and g = 9.80665 m/s²; landing time h / v; drift = wind · time; opening force
    //! ½ ρ v_open² C_D S with v_open = `opening_speed_m_s`; an envelope check v ≤ `max_speed_m_s`.
    //! A mass below `fail_below_kg` fails the run (to exercise failure recording); a landing
    //! faster than `max_speed_m_s` also gives a warning (to exercise warning counts).

    use serde::{Deserialize, Serialize};
    use serde_json::{Value, json};

    use super::{SimFailure, TypedSim};

    /// The toy case.
    #[derive(Clone, Debug, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct ToyCase {
        /// Suspended mass \[kg\].
        pub mass_kg: f64,
        /// Canopy area \[m²\].
        pub area_m2: f64,
        /// Canopy drag coefficient.
        pub cd: f64,
        /// Release altitude \[m\].
        pub altitude_m: f64,
        /// Wind [m/s].
        pub wind_m_s: f64,
        /// Speed at canopy opening [m/s].
        pub opening_speed_m_s: f64,
        /// Envelope: maximum landing speed [m/s].
        pub max_speed_m_s: f64,
        /// Runs with a mass below this fail \[kg\].
        pub fail_below_kg: f64,
    }

    impl ToyCase {
        /// A nominal toy case: 10 kg under 5 m² at C_D 0.8 from 1000 m.
        pub fn nominal() -> Self {
            Self {
                mass_kg: 10.0,
                area_m2: 5.0,
                cd: 0.8,
                altitude_m: 1000.0,
                wind_m_s: 3.0,
                opening_speed_m_s: 40.0,
                max_speed_m_s: 7.0,
                fail_below_kg: 0.0,
            }
        }

        /// Validation: positive mass, area, C_D and altitude.
        pub fn validate(&self) -> Result<(), String> {
            for (name, x) in [
                ("mass_kg", self.mass_kg),
                ("area_m2", self.area_m2),
                ("cd", self.cd),
                ("altitude_m", self.altitude_m),
            ] {
                if !(x.is_finite() && x > 0.0) {
                    return Err(format!("{name} = {x} must be a positive number"));
                }
            }
            Ok(())
        }
    }

    /// The toy run: the summary of module docs.
    pub fn run(c: &ToyCase) -> Result<Value, SimFailure> {
        if c.mass_kg < c.fail_below_kg {
            return Err(format!(
                "mass {} kg below {} kg: no landing",
                c.mass_kg, c.fail_below_kg
            )
            .into());
        }
        let rho = 1.225;
        let v = (2.0 * c.mass_kg * 9.806_65 / (rho * c.cd * c.area_m2)).sqrt();
        let t = c.altitude_m / v;
        let force = 0.5 * rho * c.opening_speed_m_s.powi(2) * c.cd * c.area_m2;
        let warnings: Vec<Value> = if v > c.max_speed_m_s {
            vec![json!({"code": "landing_fast", "field": "max_speed_m_s",
                "message": format!("lands at {v} m/s, above {} m/s", c.max_speed_m_s)})]
        } else {
            Vec::new()
        };
        Ok(json!({
            "landing": {"speed_m_s": v, "time_s": t, "range_m": c.wind_m_s * t},
            "stages": [{"name": "main", "peak_force": {"force_N": force}, "envelope": {"pass": v <= c.max_speed_m_s}}],
            "warnings": warnings,
        }))
    }

    /// The toy simulator.
    pub fn simulator() -> TypedSim<ToyCase> {
        TypedSim::new("toy", |c| Ok(c.validate()?), run)
    }
}
