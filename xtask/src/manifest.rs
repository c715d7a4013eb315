//! The ParSim/TumSim validation cases listed in `validation/cases/manifest.ron`.
//!
//! Each entry names a case file (an example in `examples/` is referenced by its path, never
//! copied), optional parameter overrides applied to the case's JSON form (the way edl-study
//! overrides parameters), the quantities to compare, their references and their gates, and
//! the plots to draw. Gates come from the issues (ASPIRE and Stratos III from issue 4); a
//! quantity the paper's figures cannot reproduce is `NotGated`, and the case's notes say why.
//!
//! Closed-form references (Kepler orbit, tanh drop, steady descent) are computed from the
//! case's own inputs, so that the case file is the single source of its parameters.
//!
//! Every row is of a kind: `Reference` (an independent reference, counted in the report's
//! headline) or `Consistency` (edl against its own inputs or a second run of itself, counted
//! apart). The kind is declared in the manifest and checked against how the row is built
//! ([`row_problem`]), so that a case input can never be counted as a validation.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use serde::Deserialize;
use serde_json::Value;

use crate::model::{CaseResult, Category, Check, Plot, Section, Tolerance, num};
use crate::plot::{Panel, Series, render, thin};
use crate::reference::{Kind, References};
use crate::util::{interp, json_f64, json_get, json_set};

/// Which simulator runs the case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum Engine {
    /// edl-parsim (3DOF).
    ParSim,
    /// edl-tumsim (6DOF).
    TumSim,
}

/// A number taken from a run (or computed from the case's inputs).
#[derive(Clone, Debug, Deserialize)]
pub enum ValueSource {
    /// A key of summary.json, e.g. `stages[0].deploy.time_s`.
    Summary(String),
    /// A field of the element of a summary array whose fields equal the given JSON values,
    /// e.g. the `dominant_frequency_hz` of the `oscillations` entry with `column` "q_deg_s".
    SummaryFind {
        /// Path of the array in summary.json.
        array: String,
        /// (field, JSON text of the value it must equal).
        matches: Vec<(String, String)>,
        /// The field to read.
        field: String,
    },
    /// A field of the case (its JSON form), e.g. `body.mass_kg`.
    Input(String),
    /// A constant.
    Const(f64),
    /// The largest value of a trajectory column.
    SeriesMax(String),
    /// The smallest value of a trajectory column.
    SeriesMin(String),
    /// The last value of a trajectory column.
    SeriesLast(String),
    /// A trajectory column interpolated at a time.
    SeriesAt {
        /// Column name.
        column: String,
        /// The time.
        time: Box<ValueSource>,
    },
    /// The last sample of a column strictly before a time (e.g. just before a deployment).
    SeriesBefore {
        /// Column name.
        column: String,
        /// The time.
        time: Box<ValueSource>,
    },
    /// The largest |column(t) − f(t)| over the samples, f a closed form.
    SeriesMaxDeviation {
        /// Column name.
        column: String,
        /// The closed form.
        model: Box<ClosedForm>,
    },
    /// Dominant frequency \[Hz\] of a column's oscillation in [from_s, to_s], from the mean
    /// period between successive upward crossings of its mean.
    DominantFrequency {
        /// Column name.
        column: String,
        /// Window start \[s\].
        from_s: f64,
        /// Window end \[s\].
        to_s: f64,
    },
    /// a / b.
    Ratio(Box<ValueSource>, Box<ValueSource>),
    /// a + b.
    Sum(Box<ValueSource>, Box<ValueSource>),
    /// a − b.
    Difference(Box<ValueSource>, Box<ValueSource>),
    /// a · b.
    Product(Box<ValueSource>, Box<ValueSource>),
    /// A closed-form value.
    Closed(Box<ClosedForm>),
}

/// Closed-form references.
#[derive(Clone, Debug, Deserialize)]
pub enum ClosedForm {
    /// Drag-free flight from a horizontal start (apoapsis) at radius R + h with speed v over a
    /// point-mass sphere (μ, R): the time, ground range (R·Δθ) and speed at r = R.
    Kepler {
        /// Start altitude \[m\].
        altitude_m: Box<ValueSource>,
        /// Start speed (horizontal) [m/s].
        speed_m_s: Box<ValueSource>,
        /// Sphere radius \[m\].
        radius_m: Box<ValueSource>,
        /// Gravitational parameter [m³/s²].
        mu_m3_s2: Box<ValueSource>,
        /// Which output.
        output: KeplerOutput,
    },
    /// Vertical drop from rest in constant density and gravity: v(t) = v_t tanh(g t / v_t),
    /// v_t = √(2 m g / (ρ C_D A)); fallen distance (v_t²/g) ln cosh(g t / v_t).
    TanhDrop {
        /// Terminal speed [m/s].
        terminal_speed_m_s: Box<ValueSource>,
        /// Gravity [m/s²].
        g_m_s2: Box<ValueSource>,
        /// Drop height \[m\] (for the landing time and speed).
        height_m: Box<ValueSource>,
        /// Which output.
        output: DropOutput,
    },
    /// Terminal speed √(2 m g / (ρ · CdS)).
    TerminalSpeed {
        /// Mass \[kg\].
        mass_kg: Box<ValueSource>,
        /// Gravity [m/s²].
        g_m_s2: Box<ValueSource>,
        /// Density [kg/m³].
        density_kg_m3: Box<ValueSource>,
        /// Drag area C_D·S \[m²\].
        drag_area_m2: Box<ValueSource>,
    },
}

/// Outputs of the Kepler closed form.
#[derive(Clone, Copy, Debug, Deserialize)]
pub enum KeplerOutput {
    /// Time to reach r = R \[s\].
    FlightTime,
    /// Ground range R·Δθ \[m\].
    Range,
    /// Speed at r = R [m/s].
    ImpactSpeed,
}

/// Outputs of the tanh-drop closed form.
#[derive(Clone, Copy, Debug, Deserialize)]
pub enum DropOutput {
    /// Speed as a function of the run's time (for SeriesMaxDeviation).
    SpeedAtTime,
    /// Landing time \[s\].
    LandingTime,
    /// Landing speed [m/s].
    LandingSpeed,
}

/// What a quantity is compared with.
#[derive(Clone, Debug, Deserialize)]
pub enum Against {
    /// A figure of validation/reference (its `value`).
    Figure(String),
    /// The paper's ParSim value given beside a figure (its `parsim`).
    PaperParSim(String),
    /// The paper's TumSim value given beside a figure (its `tumsim`).
    PaperTumSim(String),
    /// The same value in a second run of the case with further overrides (for example tight
    /// integration tolerances): the reference is that run's value.
    Variant {
        /// Label of the reference column.
        label: String,
        /// Overrides applied on top of the case's own.
        overrides: Vec<(String, String)>,
        /// Unit of the value (after `scale`).
        #[serde(default)]
        unit: String,
    },
    /// A value computed here (closed form or constant), with a label for the table.
    Computed {
        /// Label of the reference column.
        label: String,
        /// Quantity name.
        quantity: String,
        /// Unit.
        unit: String,
        /// The value.
        value: ValueSource,
    },
}

/// How a check is gated.
#[derive(Clone, Debug, Deserialize)]
pub enum Gate {
    /// Relative tolerance.
    Rel(f64),
    /// Absolute tolerance in the reference's unit.
    Abs(f64),
    /// Shown, not gated.
    NotGated,
    /// A condition (for booleans).
    Condition,
}

/// One compared quantity.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckSpec {
    /// Overrides the quantity name of the figure.
    #[serde(default)]
    pub quantity: Option<String>,
    /// What edl's value is.
    pub value: ValueSource,
    /// Multiplies edl's value into the reference's unit (e.g. 0.001 for N → kN).
    #[serde(default = "one")]
    pub scale: f64,
    /// The reference.
    pub against: Against,
    /// The gate.
    pub gate: Gate,
    /// Remark for the table.
    #[serde(default)]
    pub note: Option<String>,
    /// Checks of one group share one row of the headline table.
    #[serde(default)]
    pub group: Option<String>,
    /// `Reference` (the default) or `Consistency`. A row whose value is a case input, whose
    /// reference is a second run of the case (`Variant`) or a paper input must say
    /// `Consistency` ([`CheckSpec::required_category`]): it compares edl with itself or with
    /// its own inputs, not with an independent reference.
    #[serde(default)]
    pub kind: Category,
    /// Why a `NotGated` row is not gated (overrides the case's `ungated_reason`).
    #[serde(default)]
    pub reason: Option<String>,
}

impl CheckSpec {
    /// The category this row must declare, if its construction fixes one: `Consistency` for
    /// a case input, a second run of the case, or a paper input.
    pub fn required_category(&self, refs: &References) -> Option<Category> {
        let input = matches!(self.value, ValueSource::Input(_));
        let variant = matches!(self.against, Against::Variant { .. });
        let paper_input = match &self.against {
            Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) => {
                refs.get(id).is_ok_and(|f| f.kind == Kind::PaperInput)
            }
            _ => false,
        };
        (input || variant || paper_input).then_some(Category::Consistency)
    }
}

fn one() -> f64 {
    1.0
}

/// A boolean condition on the run.
#[derive(Clone, Debug, Deserialize)]
pub enum Condition {
    /// Every stage's `envelope.pass` is true (and there is at least one stage).
    EnvelopesPass,
}

/// A plot of a case.
#[derive(Clone, Debug, Deserialize)]
pub enum PlotSpec {
    /// Altitude, speed and forces over time (the paper's Figs. 11–16), with the paper's
    /// (time, speed) points as markers.
    Trajectory {
        /// (time figure id, speed figure id) pairs.
        #[serde(default)]
        speed_points: Vec<(String, String)>,
    },
    /// Force over time around a stage's deployment (deployment and inflation load).
    Load {
        /// Stage index.
        stage: usize,
        /// Seconds shown before line stretch.
        before_s: f64,
        /// Seconds shown after.
        after_s: f64,
        /// A figure in kN whose value (and ParSim value) are drawn at edl's peak time.
        peak_figure: Option<String>,
    },
    /// TumSim attitude: Euler angles, body rates and total angle of attack over time (the
    /// paper's Figs. 19 and 20).
    Attitude(),
    /// Speed and altitude of this (ParSim) case against a TumSim case (Figs. 21 and 22).
    AgainstTumSim {
        /// The TumSim case file.
        path: String,
    },
}

/// One manifest entry.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Stable id (anchor, plot prefix).
    pub id: String,
    /// Heading.
    pub title: String,
    /// Simulator.
    pub engine: Engine,
    /// Case file, relative to the workspace root.
    pub path: String,
    /// Overrides: (JSON path in the case, JSON text of the new value).
    #[serde(default)]
    pub overrides: Vec<(String, String)>,
    /// Source of the references (markdown).
    pub source: String,
    /// What is compared (markdown).
    pub description: String,
    /// Extra paragraphs (markdown), e.g. why a quantity is not gated.
    #[serde(default)]
    pub notes: Vec<String>,
    /// The short reason, listed in the headline, why this case's `NotGated` rows are not gated
    /// (a row's own `reason` takes precedence). Every `NotGated` reference row needs one.
    #[serde(default)]
    pub ungated_reason: Option<String>,
    /// The compared quantities.
    pub checks: Vec<CheckSpec>,
    /// Conditions: (condition, gated).
    #[serde(default)]
    pub conditions: Vec<(Condition, bool)>,
    /// Plots.
    #[serde(default)]
    pub plots: Vec<PlotSpec>,
}

/// The manifest.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Cases in report order.
    pub cases: Vec<CaseSpec>,
}

impl Manifest {
    /// Reads the manifest.
    pub fn load(path: &Path) -> Result<Manifest> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let m: Manifest =
            ron::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        let mut ids = std::collections::BTreeSet::new();
        for c in &m.cases {
            if !ids.insert(c.id.clone()) {
                bail!("{}: duplicate case id {}", path.display(), c.id);
            }
        }
        Ok(m)
    }
}

/// A finished run: the case as JSON, the summary as JSON, and the trajectory columns.
#[derive(Debug)]
pub struct Run {
    input: Value,
    summary: Value,
    columns: Vec<String>,
    series: BTreeMap<String, Vec<f64>>,
}

impl Run {
    /// The trajectory column `name`.
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        self.series
            .get(name)
            .map(Vec::as_slice)
            .with_context(|| format!("no trajectory column `{name}`"))
    }
    fn time(&self) -> Result<&[f64]> {
        self.column("time_s")
    }
}

fn collect_series(columns: Vec<String>, get: impl Fn(&str) -> Option<Vec<f64>>) -> Run {
    let mut series = BTreeMap::new();
    for c in &columns {
        if let Some(v) = get(c) {
            series.insert(c.clone(), v);
        }
    }
    Run {
        input: Value::Null,
        summary: Value::Null,
        columns,
        series,
    }
}

fn apply_overrides(mut v: Value, overrides: &[(String, String)]) -> Result<Value> {
    for (path, text) in overrides {
        let new: Value = serde_json::from_str(text)
            .with_context(|| format!("override `{path}`: bad JSON `{text}`"))?;
        json_set(&mut v, path, new).with_context(|| format!("override `{path}`"))?;
    }
    Ok(v)
}

/// Runs one case file with overrides.
pub fn run_file(engine: Engine, path: &Path, overrides: &[(String, String)]) -> Result<Run> {
    match engine {
        Engine::ParSim => {
            let case = edl_parsim::ParSimCase::from_path(path).map_err(|e| anyhow!("{e}"))?;
            let input = serde_json::to_value(&case)?;
            let case: edl_parsim::ParSimCase = if overrides.is_empty() {
                case
            } else {
                let v = apply_overrides(input.clone(), overrides)?;
                serde_json::from_value(v).context("case after overrides")?
            };
            let input = serde_json::to_value(&case)?;
            let out = edl_parsim::run_in(&case, path.parent()).map_err(|e| anyhow!("{e}"))?;
            let mut run = collect_series(out.trajectory_columns(), |c| out.series(c));
            run.summary = serde_json::to_value(out.summary())?;
            run.input = input;
            Ok(run)
        }
        Engine::TumSim => {
            let case = edl_tumsim::TumSimCase::from_path(path).map_err(|e| anyhow!("{e}"))?;
            let input = serde_json::to_value(&case)?;
            let case: edl_tumsim::TumSimCase = if overrides.is_empty() {
                case
            } else {
                let v = apply_overrides(input.clone(), overrides)?;
                serde_json::from_value(v).context("case after overrides")?
            };
            let input = serde_json::to_value(&case)?;
            let out = edl_tumsim::run_in(&case, path.parent()).map_err(|e| anyhow!("{e}"))?;
            let mut run = collect_series(out.trajectory_columns(), |c| out.series(c));
            run.summary = serde_json::to_value(out.summary())?;
            run.input = input;
            Ok(run)
        }
    }
}

fn eval(src: &ValueSource, run: &Run) -> Result<f64> {
    let v = match src {
        ValueSource::Summary(p) => {
            json_f64(&run.summary, p).with_context(|| format!("summary has no number at `{p}`"))?
        }
        ValueSource::SummaryFind {
            array,
            matches,
            field,
        } => {
            let items = json_get(&run.summary, array)
                .and_then(Value::as_array)
                .with_context(|| format!("summary has no array `{array}`"))?;
            let wanted: Vec<(&str, Value)> = matches
                .iter()
                .map(|(k, v)| Ok((k.as_str(), serde_json::from_str(v)?)))
                .collect::<Result<_>>()?;
            let item = items
                .iter()
                .find(|it| wanted.iter().all(|(k, v)| it.get(*k) == Some(v)))
                .with_context(|| format!("no entry of `{array}` matches {matches:?}"))?;
            json_f64(item, field).with_context(|| format!("`{array}` entry has no `{field}`"))?
        }
        ValueSource::Input(p) => {
            json_f64(&run.input, p).with_context(|| format!("case has no number at `{p}`"))?
        }
        ValueSource::Const(c) => *c,
        ValueSource::SeriesMax(c) => run
            .column(c)?
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max),
        ValueSource::SeriesMin(c) => run.column(c)?.iter().copied().fold(f64::INFINITY, f64::min),
        ValueSource::SeriesLast(c) => *run.column(c)?.last().context("empty column")?,
        ValueSource::SeriesAt { column, time } => {
            let t = eval(time, run)?;
            interp(run.time()?, run.column(column)?, t).context("interpolation")?
        }
        ValueSource::SeriesBefore { column, time } => {
            let t = eval(time, run)?;
            let ts = run.time()?;
            let ys = run.column(column)?;
            let i = ts.partition_point(|&x| x < t - 1e-9);
            if i == 0 {
                bail!("no sample before t = {t} s");
            }
            ys[i - 1]
        }
        ValueSource::SeriesMaxDeviation { column, model } => {
            let ts = run.time()?;
            let ys = run.column(column)?;
            let mut worst: f64 = 0.0;
            for (t, y) in ts.iter().zip(ys) {
                let f = closed_at(model, run, *t)?;
                worst = worst.max((y - f).abs());
            }
            worst
        }
        ValueSource::DominantFrequency {
            column,
            from_s,
            to_s,
        } => dominant_frequency(run.time()?, run.column(column)?, *from_s, *to_s)
            .context("no oscillation in the window")?,
        ValueSource::Ratio(a, b) => eval(a, run)? / eval(b, run)?,
        ValueSource::Sum(a, b) => eval(a, run)? + eval(b, run)?,
        ValueSource::Difference(a, b) => eval(a, run)? - eval(b, run)?,
        ValueSource::Product(a, b) => eval(a, run)? * eval(b, run)?,
        ValueSource::Closed(c) => closed_at(c, run, f64::NAN)?,
    };
    if !v.is_finite() {
        bail!("value is not finite ({v})");
    }
    Ok(v)
}

/// Mean frequency of upward mean-crossings of `ys` in [a, b].
fn dominant_frequency(ts: &[f64], ys: &[f64], a: f64, b: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = ts
        .iter()
        .zip(ys)
        .filter(|(t, _)| **t >= a && **t <= b)
        .map(|(t, y)| (*t, *y))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let mean = pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64;
    let mut crossings = Vec::new();
    for w in pts.windows(2) {
        let (t0, y0) = (w[0].0, w[0].1 - mean);
        let (t1, y1) = (w[1].0, w[1].1 - mean);
        if y0 < 0.0 && y1 >= 0.0 && y1 != y0 {
            crossings.push(t0 + (t1 - t0) * (-y0) / (y1 - y0));
        }
    }
    if crossings.len() < 2 {
        return None;
    }
    let span = crossings[crossings.len() - 1] - crossings[0];
    (span > 0.0).then(|| (crossings.len() - 1) as f64 / span)
}

/// Kepler: from apoapsis (horizontal start) at r0 with speed v0, to r = R.
fn kepler(h: f64, v0: f64, radius: f64, mu: f64, output: KeplerOutput) -> Result<f64> {
    let r0 = radius + h;
    let p = (r0 * v0).powi(2) / mu; // semi-latus rectum
    let e = 1.0 - p / r0; // r0 = p / (1 − e) at apoapsis
    if !(0.0..1.0).contains(&e) || e == 0.0 {
        bail!("Kepler closed form needs a start at apoapsis of an ellipse (e = {e})");
    }
    let cos_nu = (p / radius - 1.0) / e;
    if cos_nu.abs() > 1.0 {
        bail!("the orbit does not reach the surface");
    }
    // From ν = π (apoapsis) onward to the first ν with r = R, in (π, 2π).
    let nu_impact = 2.0 * PI - cos_nu.acos();
    match output {
        KeplerOutput::Range => Ok(radius * (nu_impact - PI)),
        KeplerOutput::ImpactSpeed => {
            let a = p / (1.0 - e * e);
            Ok((mu * (2.0 / radius - 1.0 / a)).sqrt())
        }
        KeplerOutput::FlightTime => {
            let a = p / (1.0 - e * e);
            let n = (mu / a.powi(3)).sqrt();
            // Eccentric anomaly in (π, 2π) for ν in (π, 2π).
            let half = ((1.0 - e) / (1.0 + e)).sqrt() * (nu_impact / 2.0).tan();
            let mut big_e = 2.0 * half.atan();
            if big_e < 0.0 {
                big_e += 2.0 * PI;
            }
            let m_impact = big_e - e * big_e.sin();
            let m_apo = PI; // E = π at apoapsis
            Ok((m_impact - m_apo) / n)
        }
    }
}

fn closed_at(c: &ClosedForm, run: &Run, t: f64) -> Result<f64> {
    match c {
        ClosedForm::Kepler {
            altitude_m,
            speed_m_s,
            radius_m,
            mu_m3_s2,
            output,
        } => kepler(
            eval(altitude_m, run)?,
            eval(speed_m_s, run)?,
            eval(radius_m, run)?,
            eval(mu_m3_s2, run)?,
            *output,
        ),
        ClosedForm::TanhDrop {
            terminal_speed_m_s,
            g_m_s2,
            height_m,
            output,
        } => {
            let vt = eval(terminal_speed_m_s, run)?;
            let g = eval(g_m_s2, run)?;
            let h = eval(height_m, run)?;
            let t_land = vt / g * (h * g / (vt * vt)).exp().acosh();
            Ok(match output {
                DropOutput::SpeedAtTime => vt * (g * t / vt).tanh(),
                DropOutput::LandingTime => t_land,
                DropOutput::LandingSpeed => vt * (g * t_land / vt).tanh(),
            })
        }
        ClosedForm::TerminalSpeed {
            mass_kg,
            g_m_s2,
            density_kg_m3,
            drag_area_m2,
        } => {
            let m = eval(mass_kg, run)?;
            let g = eval(g_m_s2, run)?;
            let rho = eval(density_kg_m3, run)?;
            let cds = eval(drag_area_m2, run)?;
            Ok((2.0 * m * g / (rho * cds)).sqrt())
        }
    }
}

/// A second run of a case: its extra overrides and the run (or why it failed).
type Variant = (Vec<(String, String)>, Result<Run, String>);

/// Why a manifest row is malformed for the report: a category that contradicts how the row
/// is built, or a `NotGated` reference row without a reason.
pub fn row_problem(
    spec: &CheckSpec,
    case_reason: Option<&str>,
    refs: &References,
) -> Option<String> {
    if let Some(required) = spec.required_category(refs) {
        if spec.kind != required {
            return Some(format!(
                "declared `{:?}` but compares a case input, a second run or a paper input: it \
                 must say `kind: {required:?}`",
                spec.kind
            ));
        }
    }
    let no_reason = spec.reason.is_none() && case_reason.is_none();
    if matches!(spec.gate, Gate::NotGated) && spec.kind == Category::Reference && no_reason {
        return Some(
            "a `NotGated` reference row needs a `reason` (or the case an `ungated_reason`)".into(),
        );
    }
    None
}

fn check_from_spec(
    spec: &CheckSpec,
    case_reason: Option<&str>,
    run: Option<&Run>,
    refs: &References,
    variants: &[Variant],
) -> Result<Check> {
    if let Some(problem) = row_problem(spec, case_reason, refs) {
        bail!("manifest row: {problem}");
    }
    let variant = |o: &[(String, String)]| -> Result<&Run, String> {
        match variants.iter().find(|(k, _)| k.as_slice() == o) {
            Some((_, Ok(r))) => Ok(r),
            Some((_, Err(e))) => Err(e.clone()),
            None => Err("variant run missing".into()),
        }
    };
    let value = |r: &Run| eval(&spec.value, r).map(|v| v * spec.scale);
    let (edl, err) = match run {
        Some(r) => match value(r) {
            Ok(v) => (Some(v), None),
            Err(e) => (None, Some(format!("{e:#}"))),
        },
        None => (None, None),
    };
    let tolerance = |relative_default: bool| match spec.gate {
        Gate::Rel(t) => Tolerance::Rel(t),
        Gate::Abs(t) => Tolerance::Abs(t),
        Gate::Condition => Tolerance::Condition,
        Gate::NotGated => {
            let _ = relative_default;
            Tolerance::None
        }
    };
    let mut check = match &spec.against {
        Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) => {
            let f = refs.get(id)?;
            let (reference, label, paper) = match &spec.against {
                Against::Figure(_) => {
                    let paper = match (f.parsim, f.tumsim) {
                        (Some(p), _) => Some(("ParSim".to_string(), p)),
                        (None, Some(t)) => Some(("TumSim".to_string(), t)),
                        _ => None,
                    };
                    let label = if f.approx {
                        format!("≈, {}", f.kind.label())
                    } else {
                        f.kind.label().to_string()
                    };
                    (f.value, label, paper)
                }
                Against::PaperParSim(_) => (
                    f.parsim
                        .with_context(|| format!("figure {id} has no ParSim value"))?,
                    "paper ParSim".to_string(),
                    None,
                ),
                _ => (
                    f.tumsim
                        .with_context(|| format!("figure {id} has no TumSim value"))?,
                    "paper TumSim".to_string(),
                    None,
                ),
            };
            let mut c = Check::value(
                spec.quantity.as_deref().unwrap_or(&f.quantity),
                &f.unit,
                edl,
                reference,
                &label,
                paper,
                tolerance(true),
            );
            if f.kind == Kind::PaperInput && c.note.is_empty() {
                c.note = "case input against the paper's input".into();
            }
            c
        }
        Against::Variant {
            label,
            overrides,
            unit,
        } => {
            let quantity = spec.quantity.as_deref().unwrap_or("value");
            match variant(overrides) {
                Ok(r) => match eval(&spec.value, r) {
                    Ok(reference) => Check::value(
                        quantity,
                        unit,
                        edl,
                        reference * spec.scale,
                        label,
                        None,
                        tolerance(true),
                    ),
                    Err(e) => Check::failed_run(quantity, &format!("{label}: {e:#}")),
                },
                Err(e) => Check::failed_run(quantity, &format!("{label}: {e}")),
            }
        }
        Against::Computed {
            label,
            quantity,
            unit,
            value: vs,
        } => {
            let reference = match run {
                Some(r) => eval(vs, r).ok(),
                None => None,
            };
            match reference {
                Some(reference) => Check::value(
                    spec.quantity.as_deref().unwrap_or(quantity),
                    unit,
                    edl,
                    reference,
                    label,
                    None,
                    tolerance(true),
                ),
                None => Check::failed_run(quantity, "the reference could not be computed"),
            }
        }
    };
    if let Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) = &spec.against
    {
        let source = &refs.get(id)?.source;
        check.note = if check.note.is_empty() {
            source.clone()
        } else {
            format!("{}; {source}", check.note)
        };
    }
    check.group.clone_from(&spec.group);
    check.category = spec.kind;
    if matches!(spec.gate, Gate::NotGated) {
        check.reason = spec
            .reason
            .clone()
            .or_else(|| case_reason.map(str::to_string))
            .unwrap_or_default();
    }
    if let Some(e) = err {
        check.note = e;
    } else if let Some(n) = &spec.note {
        if check.note.is_empty() {
            check.note = n.clone();
        } else {
            check.note = format!("{}; {n}", check.note);
        }
    }
    Ok(check)
}

fn condition(cond: &Condition, run: &Run) -> (Option<bool>, String) {
    match cond {
        Condition::EnvelopesPass => {
            let Some(stages) = json_get(&run.summary, "stages").and_then(Value::as_array) else {
                return (None, "summary has no `stages`".into());
            };
            if stages.is_empty() {
                return (None, "no stages".into());
            }
            let mut all = true;
            let mut detail = Vec::new();
            for (i, s) in stages.iter().enumerate() {
                let name = s
                    .get("name")
                    .and_then(Value::as_str)
                    .map_or_else(|| format!("stage {i}"), str::to_string);
                match json_get(s, "envelope.pass").and_then(Value::as_bool) {
                    Some(p) => {
                        all &= p;
                        detail.push(format!("{name}: {}", if p { "pass" } else { "FAIL" }));
                    }
                    None => {
                        return (None, format!("{name}: no `envelope.pass`"));
                    }
                }
            }
            (Some(all), detail.join(", "))
        }
    }
}

/// Runs manifest entry `index`.
pub fn run_case(manifest: &Manifest, index: usize, root: &Path, refs: &References) -> CaseResult {
    let spec = &manifest.cases[index];
    let mut section = Section {
        id: spec.id.clone(),
        title: spec.title.clone(),
        short: spec.id.clone(),
        case_files: vec![spec.path.clone()],
        source: spec.source.clone(),
        description: spec.description.clone(),
        notes: spec.notes.clone(),
        ..Section::default()
    };
    if !spec.overrides.is_empty() {
        let list: Vec<String> = spec
            .overrides
            .iter()
            .map(|(p, v)| format!("`{p}` = `{v}`"))
            .collect();
        section.description = format!(
            "{}\n\nRun with these overrides of the case file: {}.",
            section.description,
            list.join(", ")
        );
    }
    let run = run_file(spec.engine, &root.join(&spec.path), &spec.overrides);
    let run = match run {
        Ok(r) => Some(r),
        Err(e) => {
            section
                .checks
                .push(Check::failed_run("edl run", &format!("{e:#}")));
            None
        }
    };
    // Second runs of the case with further overrides, once per distinct override set.
    let mut variant_sets: Vec<Vec<(String, String)>> = Vec::new();
    for c in &spec.checks {
        if let Against::Variant { overrides, .. } = &c.against {
            if !variant_sets.contains(overrides) {
                variant_sets.push(overrides.clone());
            }
        }
    }
    let variants: Vec<Variant> = variant_sets
        .into_iter()
        .map(|extra| {
            let mut all = spec.overrides.clone();
            all.extend(extra.iter().cloned());
            let r =
                run_file(spec.engine, &root.join(&spec.path), &all).map_err(|e| format!("{e:#}"));
            (extra, r)
        })
        .collect();
    for c in &spec.checks {
        match check_from_spec(
            c,
            spec.ungated_reason.as_deref(),
            run.as_ref(),
            refs,
            &variants,
        ) {
            Ok(check) => section.checks.push(check),
            Err(e) => section
                .checks
                .push(Check::failed_run("manifest entry", &format!("{e:#}"))),
        }
    }
    for (cond, gated) in &spec.conditions {
        let (holds, detail) = match &run {
            Some(r) => condition(cond, r),
            None => (None, String::new()),
        };
        let name = match cond {
            Condition::EnvelopesPass => "every envelope check passes",
        };
        // A condition checks the run against the case's own limits (its envelope), not
        // against an independent reference.
        let mut check = Check::condition(name, holds, &detail, *gated);
        check.category = Category::Consistency;
        section.checks.push(check);
    }
    let mut plots = Vec::new();
    if let Some(r) = &run {
        for (k, p) in spec.plots.iter().enumerate() {
            match draw(spec, p, r, root, refs) {
                Ok((plot, caption)) => {
                    section.plots.push((plot.file.clone(), caption));
                    plots.push(plot);
                }
                Err(e) => section.notes.push(format!("Plot {k} not drawn: {e:#}")),
            }
        }
    }
    CaseResult {
        sections: vec![section],
        plots,
    }
}

fn pairs(run: &Run, column: &str, scale: f64) -> Result<Vec<(f64, f64)>> {
    let t = run.time()?;
    let y = run.column(column)?;
    Ok(thin(
        t.iter().zip(y).map(|(t, y)| (*t, y * scale)).collect(),
        2000,
    ))
}

/// Force columns: every `*_N` column, body drag first, total last.
fn force_columns(run: &Run) -> Vec<String> {
    let mut cols: Vec<String> = run
        .columns
        .iter()
        .filter(|c| c.ends_with("_N") && run.series.contains_key(*c))
        .cloned()
        .collect();
    cols.sort_by_key(|c| match c.as_str() {
        "body_drag_N" => 0,
        "total_force_N" => 2,
        _ => 1,
    });
    cols
}

fn draw(
    spec: &CaseSpec,
    p: &PlotSpec,
    run: &Run,
    root: &Path,
    refs: &References,
) -> Result<(Plot, String)> {
    match p {
        PlotSpec::Trajectory { speed_points } => {
            let mut markers = Vec::new();
            for (t_id, v_id) in speed_points {
                markers.push((refs.get(t_id)?.value, refs.get(v_id)?.value));
            }
            let mut speed = vec![Series::line("edl", pairs(run, "speed_m_s", 1.0)?)];
            if !markers.is_empty() {
                speed.push(Series::markers("paper (section V text)", markers));
            }
            let forces: Vec<Series> = force_columns(run)
                .iter()
                .map(|c| Ok(Series::line(c, pairs(run, c, 1e-3)?)))
                .collect::<Result<_>>()?;
            let panels = vec![
                Panel {
                    title: format!("{}: altitude", spec.title),
                    x_label: "time [s]".into(),
                    y_label: "altitude [km]".into(),
                    log_y: false,
                    series: vec![Series::line("edl", pairs(run, "altitude_m", 1e-3)?)],
                },
                Panel {
                    title: format!("{}: speed", spec.title),
                    x_label: "time [s]".into(),
                    y_label: "speed [m/s]".into(),
                    log_y: false,
                    series: speed,
                },
                Panel {
                    title: format!("{}: forces", spec.title),
                    x_label: "time [s]".into(),
                    y_label: "force [kN]".into(),
                    log_y: false,
                    series: forces,
                },
            ];
            let file = format!("{}_trajectory.svg", spec.id);
            Ok((
                Plot {
                    file,
                    svg: render(&panels, 1000, 340)?,
                },
                format!("{}: altitude, speed and forces over time", spec.title),
            ))
        }
        PlotSpec::Load {
            stage,
            before_s,
            after_s,
            peak_figure,
        } => {
            let t0 = json_f64(&run.summary, &format!("stages[{stage}].deploy.time_s"))
                .context("no deployment time")?;
            let t_peak = json_f64(&run.summary, &format!("stages[{stage}].peak_force.time_s"));
            let ts = run.time()?;
            let window = |c: &str| -> Result<Vec<(f64, f64)>> {
                let y = run.column(c)?;
                Ok(ts
                    .iter()
                    .zip(y)
                    .filter(|(t, _)| **t >= t0 - before_s && **t <= t0 + after_s)
                    .map(|(t, y)| (*t, y * 1e-3))
                    .collect())
            };
            let mut series: Vec<Series> = force_columns(run)
                .iter()
                .map(|c| Ok(Series::line(c, window(c)?)))
                .collect::<Result<_>>()?;
            if let (Some(id), Some(tp)) = (peak_figure, t_peak) {
                let f = refs.get(id)?;
                series.push(Series::markers(
                    &format!("{} ({})", f.kind.label(), num(f.value)),
                    vec![(tp, f.value)],
                ));
                if let Some(pv) = f.parsim {
                    series.push(Series::markers(
                        &format!("paper ParSim ({})", num(pv)),
                        vec![(tp, pv)],
                    ));
                }
            }
            let panel = Panel {
                title: format!("{}: deployment and inflation load", spec.title),
                x_label: "time [s]".into(),
                y_label: "force [kN]".into(),
                log_y: false,
                series,
            };
            let file = format!("{}_load_stage{stage}.svg", spec.id);
            Ok((
                Plot {
                    file,
                    svg: render(&[panel], 1000, 420)?,
                },
                format!(
                    "{}: forces around the deployment of stage {stage} ({}){}",
                    spec.title,
                    json_get(&run.summary, &format!("stages[{stage}].name"))
                        .and_then(Value::as_str)
                        .unwrap_or("unnamed"),
                    if peak_figure.is_some() {
                        "; the reference markers are drawn at edl's peak time"
                    } else {
                        ""
                    }
                ),
            ))
        }
        PlotSpec::Attitude() => {
            let panel = |title: &str, unit: &str, cols: &[(&str, &str)]| -> Result<Panel> {
                Ok(Panel {
                    title: format!("{}: {title}", spec.title),
                    x_label: "time [s]".into(),
                    y_label: unit.into(),
                    log_y: false,
                    series: cols
                        .iter()
                        .map(|(c, label)| Ok(Series::line(label, pairs(run, c, 1.0)?)))
                        .collect::<Result<_>>()?,
                })
            };
            let panels = vec![
                panel(
                    "Euler angles (3-2-1, relative to local NED; like Fig. 19)",
                    "[deg]",
                    &[
                        ("pitch_deg", "pitch θ"),
                        ("yaw_deg", "yaw ψ"),
                        ("roll_deg", "roll φ"),
                    ],
                )?,
                panel(
                    "body rates (like Fig. 20)",
                    "[deg/s]",
                    &[("p_deg_s", "p"), ("q_deg_s", "q"), ("r_deg_s", "r")],
                )?,
                panel(
                    "total angle of attack",
                    "[deg]",
                    &[("alpha_total_deg", "α_t")],
                )?,
            ];
            let file = format!("{}_attitude.svg", spec.id);
            Ok((
                Plot {
                    file,
                    svg: render(&panels, 1000, 340)?,
                },
                format!(
                    "{}: attitude, body rates and total angle of attack",
                    spec.title
                ),
            ))
        }
        PlotSpec::AgainstTumSim { path } => {
            let tum = run_file(Engine::TumSim, &root.join(path), &[])?;
            let panels = vec![
                Panel {
                    title: "Stratos III: speed, ParSim (α = 0) against TumSim (like Fig. 21)"
                        .into(),
                    x_label: "time [s]".into(),
                    y_label: "speed [m/s]".into(),
                    log_y: false,
                    series: vec![
                        Series::line("edl ParSim", pairs(run, "speed_m_s", 1.0)?),
                        Series::line("edl TumSim", pairs(&tum, "speed_m_s", 1.0)?),
                    ],
                },
                Panel {
                    title: "Stratos III: altitude, ParSim (α = 0) against TumSim (like Fig. 22)"
                        .into(),
                    x_label: "time [s]".into(),
                    y_label: "altitude [km]".into(),
                    log_y: false,
                    series: vec![
                        Series::line("edl ParSim", pairs(run, "altitude_m", 1e-3)?),
                        Series::line("edl TumSim", pairs(&tum, "altitude_m", 1e-3)?),
                    ],
                },
            ];
            let file = format!("{}_vs_tumsim.svg", spec.id);
            Ok((
                Plot {
                    file,
                    svg: render(&panels, 1000, 360)?,
                },
                format!("{}: ParSim against TumSim ({path})", spec.title),
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kepler_circular_limit_and_consistency() {
        // Nearly circular orbit at 100 km: the flight to the surface takes a long way round.
        let mu = 3.986004418e14;
        let r = 6_371_000.0;
        // Energy check: impact speed from vis-viva equals energy conservation.
        let h = 71_860.0;
        let v0 = 7390.0;
        let vi = kepler(h, v0, r, mu, KeplerOutput::ImpactSpeed).unwrap_or(f64::NAN);
        let e0 = 0.5 * v0 * v0 - mu / (r + h);
        let e1 = 0.5 * vi * vi - mu / r;
        assert!((e0 - e1).abs() < 1e-6 * e0.abs());
        let t = kepler(h, v0, r, mu, KeplerOutput::FlightTime).unwrap_or(f64::NAN);
        let range = kepler(h, v0, r, mu, KeplerOutput::Range).unwrap_or(f64::NAN);
        // Flat-Earth estimate: t ≈ sqrt(2h/g_eff) with g_eff = g − v²/r is of the same order.
        assert!(t > 100.0 && t < 2000.0, "t = {t}");
        assert!(
            range > 0.9 * v0 * t * r / (r + h) && range < 1.1 * v0 * t,
            "range = {range}"
        );
    }

    #[test]
    fn frequency_of_a_sine() {
        let ts: Vec<f64> = (0..2000).map(|i| f64::from(i) * 0.1).collect();
        let ys: Vec<f64> = ts.iter().map(|t| (2.0 * PI * 0.04 * t).sin()).collect();
        let f = dominant_frequency(&ts, &ys, 0.0, 199.0).unwrap_or(f64::NAN);
        assert!((f - 0.04).abs() < 1e-3, "f = {f}");
    }
}

#[cfg(test)]
mod file_tests {
    use super::*;
    use crate::util::workspace_root;

    /// The committed manifest parses, and every figure it names exists.
    #[test]
    fn manifest_and_references_agree() {
        let root = workspace_root();
        let refs = References::load(&root.join("validation/reference"));
        assert!(refs.is_ok(), "{refs:?}");
        let refs = refs.unwrap_or_default();
        let manifest = Manifest::load(&root.join("validation/cases/manifest.ron"));
        assert!(manifest.is_ok(), "{manifest:?}");
        let manifest = manifest.unwrap_or(Manifest { cases: vec![] });
        assert!(manifest.cases.len() >= 10);
        for case in &manifest.cases {
            for check in &case.checks {
                if let Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) =
                    &check.against
                {
                    assert!(refs.get(id).is_ok(), "{}: unknown figure {id}", case.id);
                }
            }
        }
    }

    /// Every row declares the category its construction requires (case inputs, second runs
    /// and paper inputs are consistency checks), every `NotGated` reference row has a reason,
    /// and the headline's reference rows exclude the 58 Table 5 input rows and the 9
    /// default-vs-tight rows.
    #[test]
    fn manifest_rows_are_categorised() {
        let root = workspace_root();
        let refs = References::load(&root.join("validation/reference")).unwrap_or_default();
        let manifest = Manifest::load(&root.join("validation/cases/manifest.ron"))
            .unwrap_or(Manifest { cases: vec![] });
        let mut table5 = 0;
        let mut variants = 0;
        for case in &manifest.cases {
            for check in &case.checks {
                let problem = row_problem(check, case.ungated_reason.as_deref(), &refs);
                assert!(problem.is_none(), "{}: {problem:?}", case.id);
                if check.group.as_deref() == Some("Table 5 inputs") {
                    assert_eq!(check.kind, Category::Consistency);
                    table5 += 1;
                }
                if matches!(check.against, Against::Variant { .. }) {
                    assert_eq!(check.kind, Category::Consistency);
                    variants += 1;
                }
            }
        }
        assert_eq!((table5, variants), (58, 9));
        // The α = 90 case no longer repeats the α = 0 landing-speed row.
        let a90 = manifest.cases.iter().find(|c| c.id == "stratos3_alpha90");
        assert!(a90.is_some_and(|c| c.checks.iter().all(|k| !matches!(
            &k.against,
            Against::Figure(id) if id == "stratos3_a90.landing_speed"
        ))));
    }

    /// A row comparing a case input that calls itself a reference is refused, and so is an
    /// ungated reference row without a reason.
    #[test]
    fn miscategorised_rows_are_refused() {
        let refs = References::default();
        let row = |text: &str| ron::from_str::<CheckSpec>(text);
        let input = row(
            "(value: Input(\"body.mass_kg\"), against: Computed(label: \"x\", \
                         quantity: \"m\", unit: \"kg\", value: Const(16.0)), gate: Rel(1e-12))",
        );
        assert!(input.is_ok(), "{input:?}");
        if let Ok(r) = &input {
            assert!(row_problem(r, None, &refs).is_some());
        }
        let ungated = row(
            "(value: Summary(\"landing.time_s\"), against: Computed(label: \"x\", \
                           quantity: \"t\", unit: \"s\", value: Const(1.0)), gate: NotGated)",
        );
        assert!(ungated.is_ok(), "{ungated:?}");
        if let Ok(r) = &ungated {
            assert!(row_problem(r, None, &refs).is_some());
            assert!(row_problem(r, Some("why"), &refs).is_none());
        }
    }

    /// The DRAMA state's drag-free flight: 359.1499 s and 2644.313 km (independent evaluation
    /// of the same closed form in double precision).
    #[test]
    fn kepler_from_the_drama_state() {
        let mu = 3.986004418e14;
        let t =
            kepler(71_860.0, 7390.0, 6_371_000.0, mu, KeplerOutput::FlightTime).unwrap_or(f64::NAN);
        let s = kepler(71_860.0, 7390.0, 6_371_000.0, mu, KeplerOutput::Range).unwrap_or(f64::NAN);
        assert!((t - 359.149_938_5).abs() < 1e-6, "t = {t}");
        assert!((s - 2_644_312.938).abs() < 1e-2, "s = {s}");
    }
}
