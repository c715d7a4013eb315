//! The case file: [`ParSimCase`] and its parts, defaults, parsing and validation.
//!
//! The field-by-field reference is in the crate documentation (section "Case file").

use std::path::Path;

use edl_core::case_error::{case_from_path, case_from_ron};
use edl_core::table::{Table1D, Table2D};
use serde::{Deserialize, Serialize};

use crate::error::CaseError;
pub use crate::opening::{Inflation, Overinflation};
use crate::reefing::ReefingStep;

/// Default spherical-Earth radius \[m\] (issue 4; the paper's "homogeneous spherical earth").
pub const DEFAULT_EARTH_RADIUS_M: f64 = 6_371_000.0;
/// Default gravitational parameter \[m³/s²\] (WGS-84 GM).
pub const DEFAULT_EARTH_MU_M3_S2: f64 = 3.986_004_418e14;
/// Default constant gravity of the flat-Earth option \[m/s²\] (standard gravity).
pub const DEFAULT_FLAT_G_M_S2: f64 = 9.806_65;

/// The top level of a ParSim case file (RON, starting `ParSimCase(`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParSimCase {
    /// A name for reports (default empty).
    #[serde(default)]
    pub name: String,
    /// Free text: provenance, assumptions (default empty).
    #[serde(default)]
    pub description: String,
    /// Planet shape and gravity (default: spherical Earth, R = 6 371 km, μ = WGS-84 GM).
    #[serde(default)]
    pub earth: Earth,
    /// Atmosphere (default `Us76`): an edl-atmos model, loaded once before the run (a file
    /// relative to `base_dir` of [`crate::run_in`]). The 2-D spellings `Constant(..)` and
    /// `Model(<AtmosphereModel>)` are still read ([`AtmosphereSpelling`]).
    #[serde(default, deserialize_with = "atmosphere_from_spelling")]
    pub atmosphere: edl_atmos::AtmosphereModel,
    /// Wind relative to the ground (default `None`), loaded once before the run.
    #[serde(default)]
    pub wind: edl_atmos::WindProfile,
    /// Speed factor and rotation of the wind (studies; default none).
    #[serde(default)]
    pub wind_perturbation: edl_atmos::WindPerturbation,
    /// The state at release (t = `initial.time_s`).
    pub initial: Initial,
    /// The launch site, from which the landing's drift is measured (default: the point
    /// `initial.range_m` back along the initial heading from the release point).
    #[serde(default)]
    pub launch_site: Option<LaunchSite>,
    /// The descending body.
    pub body: Body,
    /// Parachute stages in deployment order (may be empty only with `ballistic: true`).
    #[serde(default)]
    pub stages: Vec<Stage>,
    /// `true` for a free fall without parachutes: allows an empty `stages` (default false).
    #[serde(default)]
    pub ballistic: bool,
    /// Altitude of the ground at the landing site \[m\] (default 0).
    #[serde(default)]
    pub ground_altitude_m: f64,
    /// Mass contingency as a fraction (the paper's 0.1): also runs (1 − m)·mass and
    /// (1 + m)·mass and reports all three (default none).
    #[serde(default)]
    pub mass_margin: Option<f64>,
    /// Integrator and output settings (defaults: the paper's).
    #[serde(default)]
    pub integration: Integration,
    /// Step and wall-clock budget of the run (default 2 000 000 steps, 120 s; see
    /// [`edl_core::budget`]).
    #[serde(default)]
    pub budget: edl_core::budget::RunBudget,
}

/// Planet model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Earth {
    /// `Spherical` (default), `RotatingSphere`, `Wgs84` or `Flat` ([`EarthModel`]).
    #[serde(default)]
    pub model: EarthModel,
    /// Radius of the sphere \[m\] (default 6 371 000; `Spherical`, `RotatingSphere`).
    #[serde(default = "default_radius")]
    pub radius_m: f64,
    /// Gravitational parameter of the sphere \[m³/s²\] (default 3.986004418e14).
    #[serde(default = "default_mu")]
    pub mu_m3_s2: f64,
    /// Gravity of the flat model \[m/s²\] (default 9.80665; `Flat` only).
    #[serde(default = "default_g")]
    pub flat_g_m_s2: f64,
    /// Rotation rate \[rad/s\] of `RotatingSphere` and `Wgs84` (default 7.292115e-5, WGS-84;
    /// ignored by `Spherical` and `Flat`, which do not rotate).
    #[serde(default = "default_rotation")]
    pub rotation_rad_s: f64,
    /// Gravitation of `Wgs84` (default J2 with the WGS-84 constants, as TumSim;
    /// `PointMass(mu_m3_s2:)`, `J2(mu_m3_s2:, j2:, radius_m:)` or `Wgs84Normal`).
    #[serde(default)]
    pub gravity: edl_core::gravity::GravityModel,
}

fn default_radius() -> f64 {
    DEFAULT_EARTH_RADIUS_M
}
fn default_mu() -> f64 {
    DEFAULT_EARTH_MU_M3_S2
}
fn default_g() -> f64 {
    DEFAULT_FLAT_G_M_S2
}
fn default_rotation() -> f64 {
    edl_core::constants::WGS84_OMEGA
}

impl Default for Earth {
    fn default() -> Self {
        Earth {
            model: EarthModel::Spherical,
            radius_m: DEFAULT_EARTH_RADIUS_M,
            mu_m3_s2: DEFAULT_EARTH_MU_M3_S2,
            flat_g_m_s2: DEFAULT_FLAT_G_M_S2,
            rotation_rad_s: default_rotation(),
            gravity: edl_core::gravity::GravityModel::default(),
        }
    }
}

/// The planet models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum EarthModel {
    /// Spherical non-rotating Earth, gravity μ/r² (the paper's model).
    #[default]
    Spherical,
    /// The same sphere turning at `rotation_rad_s`.
    RotatingSphere,
    /// The rotating WGS-84 ellipsoid with gravity `gravity`; altitudes are geodetic heights.
    Wgs84,
    /// Flat ground, constant gravity `flat_g_m_s2`, not rotating.
    Flat,
}

/// The spellings of `atmosphere` a case file may use: every [`edl_atmos::AtmosphereModel`]
/// variant as itself (`Us76`, `Exponential(..)`, `Table(path:)`, `Constant(density_kg_m3:,
/// speed_of_sound_m_s:)`), and the 2-D ParSim spelling `Model(<AtmosphereModel>)`, which takes
/// any variant. All mean the model they name; `Us76` is one model with one out-of-range policy
/// (crate documentation) whichever way it is written. The variants are listed (not an
/// untagged fallback) so that an unknown or missing field inside one is reported at its own
/// line and column; a variant edl-atmos adds is written `Model(<it>)` until it is listed here.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum AtmosphereSpelling {
    /// `Us76`.
    Us76,
    /// `Exponential((surface_density_kg_m3:, scale_height_m:, temperature_k:, ..))`.
    Exponential(edl_atmos::Exponential),
    /// `Table(path:)`.
    Table {
        /// The CSV file.
        path: String,
    },
    /// `Constant(density_kg_m3:, speed_of_sound_m_s:)`.
    Constant {
        /// Density \[kg/m³\].
        density_kg_m3: f64,
        /// Speed of sound \[m/s\].
        speed_of_sound_m_s: f64,
    },
    /// `Sounding(path:, format:, blending_height_m:)`.
    Sounding {
        /// The sounding file.
        path: String,
        /// `Uwyo`, `Csv` or `Auto` (default).
        #[serde(default)]
        format: edl_atmos::SoundingFormat,
        /// Height over which the sounding blends into US76 above its top \[m\] (default
        /// 10 000).
        #[serde(default = "default_blending_height")]
        blending_height_m: f64,
    },
    /// `Model(<AtmosphereModel>)`, as 2-D ParSim files wrote it.
    Model(edl_atmos::AtmosphereModel),
}

fn default_blending_height() -> f64 {
    edl_atmos::blended::DEFAULT_BLENDING_HEIGHT_M
}

impl From<AtmosphereSpelling> for edl_atmos::AtmosphereModel {
    fn from(s: AtmosphereSpelling) -> Self {
        use edl_atmos::AtmosphereModel as M;
        match s {
            AtmosphereSpelling::Us76 => M::Us76,
            AtmosphereSpelling::Exponential(e) => M::Exponential(e),
            AtmosphereSpelling::Table { path } => M::Table { path },
            AtmosphereSpelling::Constant {
                density_kg_m3,
                speed_of_sound_m_s,
            } => M::Constant {
                density_kg_m3,
                speed_of_sound_m_s,
            },
            AtmosphereSpelling::Sounding {
                path,
                format,
                blending_height_m,
            } => M::Sounding {
                path,
                format,
                blending_height_m,
            },
            AtmosphereSpelling::Model(m) => m,
        }
    }
}

fn atmosphere_from_spelling<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<edl_atmos::AtmosphereModel, D::Error> {
    AtmosphereSpelling::deserialize(d).map(Into::into)
}

/// The launch site (drift is measured from it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchSite {
    /// Geodetic latitude \[deg\], [−90, 90].
    pub latitude_deg: f64,
    /// Longitude \[deg\], [−180, 360).
    pub longitude_deg: f64,
    /// Height of the site above the reference surface \[m\] (default 0; reported, the drift is
    /// horizontal).
    #[serde(default)]
    pub altitude_m: f64,
}

/// The state at release (apogee in the paper's cases).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Geometric altitude \[m\].
    pub altitude_m: f64,
    /// Ground range already flown from the launch site along the initial heading \[m\]
    /// (default 0; the 2-D meaning; not together with `launch_site`).
    #[serde(default)]
    pub range_m: f64,
    /// Speed \[m/s\] (0 is allowed: a drop from rest).
    pub speed_m_s: f64,
    /// Flight-path angle above the local horizontal \[deg\], −90 … 90 (default 0).
    #[serde(default)]
    pub flight_path_angle_deg: f64,
    /// Time at release \[s\] (default 0).
    #[serde(default)]
    pub time_s: f64,
    /// Geodetic latitude of the release point \[deg\], [−90, 90] (default 0).
    #[serde(default)]
    pub latitude_deg: f64,
    /// Longitude of the release point \[deg\], [−180, 360) (default 0).
    #[serde(default)]
    pub longitude_deg: f64,
    /// Azimuth of the Earth-relative velocity, clockwise from north \[deg\], [0, 360)
    /// (default 90: east, the 2-D cases' downrange).
    #[serde(default = "default_heading")]
    pub heading_deg: f64,
}

fn default_heading() -> f64 {
    90.0
}

/// The descending body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// Diameter \[m\]; the reference area is π d²/4 unless `reference_area_m2` is given.
    pub diameter_m: f64,
    /// Reference area of the drag coefficients \[m²\] (default π d²/4).
    #[serde(default)]
    pub reference_area_m2: Option<f64>,
    /// Nose radius for the Sutton–Graves heat flux \[m\].
    pub nose_radius_m: f64,
    /// Drag coefficient.
    pub drag: BodyDrag,
    /// Angle of attack in free fall \[deg\] (default 0); stages may change it
    /// (`Stage::body_alpha_after_deg`).
    #[serde(default)]
    pub alpha_deg: f64,
    /// Whether the body's drag acts under the canopies (default true, as in the paper).
    #[serde(default = "default_true")]
    pub drag_under_canopy: bool,
}

fn default_true() -> bool {
    true
}

/// Body drag coefficient models.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum BodyDrag {
    /// The same C_D at every Mach number and angle of attack.
    Constant {
        /// C_D \[-\] (0 allowed: no drag).
        cd: f64,
    },
    /// C_D over Mach, the same for every angle of attack.
    Mach {
        /// `(x: [Mach..], y: [C_D..])`.
        cd_over_mach: Table1D,
    },
    /// One C_D-over-Mach table per angle of attack; every angle the case uses must be listed.
    PerAlpha {
        /// The tables.
        tables: Vec<AlphaTable>,
    },
    /// One table over Mach × angle of attack: `(x: [Mach..], y: [alpha_deg..], z: [..])`,
    /// row-major in Mach, bilinear.
    MachAlpha {
        /// The table.
        cd_mach_alpha_deg: Table2D,
    },
}

/// C_D over Mach at one angle of attack.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlphaTable {
    /// Angle of attack \[deg\].
    pub alpha_deg: f64,
    /// `(x: [Mach..], y: [C_D..])`.
    pub cd_over_mach: Table1D,
}

/// One parachute stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// Name (unique; used in column names `force_<name>_N`).
    pub name: String,
    /// Nominal (reference) area S0 of C_D0 \[m²\]; give this or `nominal_diameter_m`.
    #[serde(default)]
    pub area_m2: Option<f64>,
    /// Nominal diameter D0 \[m\] (S0 = π D0²/4); give this or `area_m2`.
    #[serde(default)]
    pub nominal_diameter_m: Option<f64>,
    /// Drag coefficient at M = 0 on S0 \[-\].
    pub cd0: f64,
    /// Optional factor on `cd0` over Mach: C_D(M) = cd0·f(M) (default none: f = 1).
    #[serde(default)]
    pub cd_mach_factor: Option<Table1D>,
    /// When the stage is deployed (armed when the previous stage is triggered).
    pub trigger: Trigger,
    /// Time from the trigger to line stretch \[s\] (default 0).
    #[serde(default)]
    pub delay_s: f64,
    /// How the drag area grows from line stretch (to the first reefed area when the stage is
    /// reefed), and the reported load ([`crate::opening`]).
    pub inflation: Inflation,
    /// Reefing steps (default none: the stage opens to its full drag area at once). Each holds
    /// the canopy at a fraction of its drag area until its disreef ([`crate::reefing`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reefing: Vec<ReefingStep>,
    /// Suspension line length \[m\]: the unstretched length L of the lines with a
    /// `deployment`, else only reported (the paper's model has no line-stretch dynamics).
    #[serde(default)]
    pub line_length_m: Option<f64>,
    /// Deployment on elastic lines: pack ejection, line stretch, snatch and opening loads
    /// carried by the lines ([`crate::deployment`]; default none: the instantaneous line
    /// stretch of the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deployment: Option<crate::deployment::Deployment>,
    /// Whether the previous stage is released at this stage's line stretch (default false).
    #[serde(default)]
    pub release_previous: bool,
    /// Angle of attack of the body from this stage's line stretch on \[deg\] (default: unchanged).
    #[serde(default)]
    pub body_alpha_after_deg: Option<f64>,
    /// Limits checked at deployment and over the opening.
    #[serde(default)]
    pub envelope: Envelope,
}

/// Deployment triggers. The stage is armed when the previous one is triggered (the first
/// stage at release).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Trigger {
    /// Altitude falling through a value \[m\]; fires at once if armed below it.
    AltitudeBelow {
        /// Altitude \[m\].
        altitude_m: f64,
    },
    /// A time after release (t − `initial.time_s`) \[s\]; fires at once if armed later.
    TimeAfterRelease {
        /// Time \[s\].
        time_s: f64,
    },
    /// A time after the previous stage's trigger (after release for the first stage) \[s\].
    TimeAfterPrevious {
        /// Time \[s\].
        time_s: f64,
    },
    /// Mach number falling through a value (a downward crossing after arming).
    MachBelow {
        /// Mach \[-\].
        mach: f64,
    },
    /// Dynamic pressure falling through a value (a downward crossing after arming).
    DynamicPressureBelow {
        /// Dynamic pressure \[Pa\].
        #[serde(rename = "dynamic_pressure_Pa")]
        dynamic_pressure_pa: f64,
    },
    /// The first of several triggers.
    FirstOf {
        /// The triggers (at least one).
        triggers: Vec<Trigger>,
    },
    /// A barometric altimeter's filtered reading at or below a value, at one of its samples
    /// ([`crate::sensor`]: noise, first-order lag, sample rate); fires at once if its first
    /// sample, at arming, is already there.
    BarometricBelow {
        /// Altitude \[m\] the filtered reading must reach.
        altitude_m: f64,
        /// The altimeter.
        #[serde(default)]
        sensor: BaroSensor,
    },
    /// `delay_s` after a barometric altimeter detects apogee: the first sample whose filtered
    /// reading is below the previous one ([`crate::sensor`]).
    AfterApogee {
        /// Time from the detection to the trigger \[s\] (default 0).
        #[serde(default)]
        delay_s: f64,
        /// The altimeter.
        #[serde(default)]
        sensor: BaroSensor,
    },
}

/// A barometric altimeter as a trigger sees it ([`crate::sensor`]): the true altitude plus
/// Gaussian noise, sampled at a fixed rate from the moment its stage is armed, through a
/// first-order lag. The defaults are an ideal sensor sampled at 100 Hz.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaroSensor {
    /// Standard deviation of each sample's noise \[m\] (default 0).
    #[serde(default)]
    pub noise_m: f64,
    /// Time constant τ of the first-order lag \[s\] (default 0: no lag).
    #[serde(default)]
    pub lag_s: f64,
    /// Samples per second \[Hz\] (default 100).
    #[serde(default = "default_sample_rate")]
    pub sample_rate_hz: f64,
    /// Seed of the noise (default 0): the same seed, the same noise, bit for bit. A whole
    /// number in [0, 2⁶⁴); a number with a fraction (what a study's draw from a continuous
    /// distribution gives, e.g. `Uniform(low: 0, high: 1e9)`) is rounded down.
    #[serde(default, deserialize_with = "whole_seed")]
    pub seed: u64,
}

fn default_sample_rate() -> f64 {
    100.0
}

/// A seed from a whole number, or from a non-negative number rounded down ([`BaroSensor::seed`]).
fn whole_seed<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    struct Seed;
    impl serde::de::Visitor<'_> for Seed {
        type Value = u64;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a seed: a number in [0, 2^64), rounded down")
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<u64, E> {
            Ok(v)
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<u64, E> {
            u64::try_from(v).map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<u64, E> {
            // 2^64 as f64 is exact; `as` saturates, so the range is checked first
            if (0.0..18_446_744_073_709_551_616.0).contains(&v) {
                Ok(v.floor() as u64)
            } else {
                Err(E::invalid_value(serde::de::Unexpected::Float(v), &self))
            }
        }
    }
    d.deserialize_any(Seed)
}

impl Default for BaroSensor {
    fn default() -> Self {
        BaroSensor {
            noise_m: 0.0,
            lag_s: 0.0,
            sample_rate_hz: default_sample_rate(),
            seed: 0,
        }
    }
}

/// A closed range `min ..= max`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// A stage's envelope (every field optional: unset = not checked).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Envelope {
    /// Maximum reported force of this canopy \[N\].
    #[serde(default, rename = "max_force_N")]
    pub max_force_n: Option<f64>,
    /// Allowed dynamic pressure at line stretch \[Pa\].
    #[serde(default, rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure_pa: Option<Range>,
    /// Allowed Mach number at line stretch \[-\].
    #[serde(default)]
    pub mach: Option<Range>,
}

/// Integrator and output settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Integration {
    /// Relative tolerance (default 5e-5, the paper's).
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance (default 5e-8, the paper's).
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Largest step with no canopy inflating \[s\] (default 1, the paper's).
    #[serde(default = "default_max_step")]
    pub max_step_free_fall_s: f64,
    /// Largest step while a canopy inflates, as a fraction of its inflation time (default 0.01).
    #[serde(default = "default_infl_fraction")]
    pub max_step_inflation_fraction: f64,
    /// Trajectory output interval \[s\] (default 0.1); events are always written too.
    #[serde(default = "default_output_step")]
    pub output_step_s: f64,
    /// Time limit after release \[s\] (default 36 000): a run that has not landed by then is an
    /// error.
    #[serde(default = "default_max_time")]
    pub max_time_s: f64,
}

fn default_rtol() -> f64 {
    5e-5
}
fn default_atol() -> f64 {
    5e-8
}
fn default_max_step() -> f64 {
    1.0
}
fn default_infl_fraction() -> f64 {
    0.01
}
fn default_output_step() -> f64 {
    0.1
}
fn default_max_time() -> f64 {
    36_000.0
}

impl Default for Integration {
    fn default() -> Self {
        Integration {
            rtol: default_rtol(),
            atol: default_atol(),
            max_step_free_fall_s: default_max_step(),
            max_step_inflation_fraction: default_infl_fraction(),
            output_step_s: default_output_step(),
            max_time_s: default_max_time(),
        }
    }
}

impl Body {
    /// Reference area \[m²\]: `reference_area_m2` or π d²/4.
    pub fn area_m2(&self) -> f64 {
        self.reference_area_m2
            .unwrap_or(std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0)
    }
}

impl Stage {
    /// Nominal area S0 \[m²\] (from the area or the nominal diameter).
    pub fn nominal_area_m2(&self) -> f64 {
        match (self.area_m2, self.nominal_diameter_m) {
            (Some(a), _) => a,
            (None, Some(d)) => std::f64::consts::PI * d * d / 4.0,
            (None, None) => f64::NAN,
        }
    }

    /// Nominal diameter D0 \[m\] (from the diameter or the area).
    pub fn nominal_diameter(&self) -> f64 {
        match (self.nominal_diameter_m, self.area_m2) {
            (Some(d), _) => d,
            (None, Some(a)) => (4.0 * a / std::f64::consts::PI).sqrt(),
            (None, None) => f64::NAN,
        }
    }
}

impl ParSimCase {
    /// Parses a RON case (`ParSimCase(..)`) and validates it. `file_name` is used in messages.
    ///
    /// `Option` fields may be written bare (`area_m2: 0.2`) or as `Some(0.2)`. Errors carry the
    /// file, line, column and field path (also for validation errors, located in the text).
    pub fn from_ron_str(text: &str, file_name: &str) -> Result<Self, CaseError> {
        case_from_ron(text, file_name, Self::validate)
    }

    /// [`ParSimCase::from_ron_str`], then the files the case names are read relative to
    /// `base_dir` and checked ([`ParSimCase::validate_in`]); a bad file is located at its field
    /// in the text (or at the sounding file's own line).
    pub fn from_ron_str_in(
        text: &str,
        file_name: &str,
        base_dir: Option<&Path>,
    ) -> Result<Self, CaseError> {
        case_from_ron(text, file_name, |case: &Self| case.validate_in(base_dir))
    }

    /// Reads, parses and validates a case file, with its files relative to its folder (see
    /// [`ParSimCase::from_ron_str_in`]).
    pub fn from_path(path: &Path) -> Result<Self, CaseError> {
        case_from_path(path, |case: &Self, base_dir| case.validate_in(base_dir))
    }

    /// The case as RON text (pretty), which [`ParSimCase::from_ron_str`] reads back.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().struct_names(true);
        ron::ser::to_string_pretty(self, config).unwrap_or_default()
    }

    /// Rejects the impossible before any simulation: every number outside its allowed range
    /// and the cross-field rules (crate documentation, "Case file"); the error names the field
    /// path, the value and the allowed range.
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::validate::validate(self)
    }

    /// [`ParSimCase::validate`], then what needs the case file's folder: the atmosphere and
    /// wind files are read (relative to `base_dir`, as [`crate::run_in`] reads them) and
    /// checked, so that a missing or bad file is an input error (`atmosphere.path`,
    /// `wind.path`, or the sounding file's own line) before the run.
    pub fn validate_in(&self, base_dir: Option<&Path>) -> Result<(), CaseError> {
        self.validate()?;
        crate::validate::files(self, base_dir)
    }
}
