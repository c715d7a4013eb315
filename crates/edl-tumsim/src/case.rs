//! The TumSim case file: every input of a run, as plain serde data.
//!
//! A case file is RON and starts with the struct name, `TumSimCase(`. Unknown fields are
//! rejected (`deny_unknown_fields`), optional fields have the documented defaults, units are
//! in the field names, and angles are in degrees in the file (radians inside). `Option` fields
//! may be written bare (`stop_altitude_m: 4000.0`) or as `Some(..)`/`None`.
//!
//! ```ron
//! TumSimCase(
//!     name: "NESC check-case 2",
//!     earth: Wgs84,
//!     gravity: J2(mu_m3_s2: 3.986004418e14, j2: 1.08262982e-3, radius_m: 6378137.0),
//!     body: (mass_kg: 2.26796,
//!            inertia_kg_m2: (ixx: 0.00256822, iyy: 0.00842101, izz: 0.00975466)),
//!     aero: None,
//!     initial: (latitude_deg: 0.0, longitude_deg: 0.0, altitude_m: 9144.0,
//!               p_deg_s: 10.0, q_deg_s: 20.0, r_deg_s: 30.0),
//!     stop: (end_time_s: 30.0),
//! )
//! ```
//!
//! [`TumSimCase::validate`] rejects every number outside its allowed range ([`limits`], listed
//! in the crate documentation; NaN and infinity lie in none) and the impossible (an inertia
//! tensor that is not a physical one, tables that are not strictly increasing, an output grid
//! over its size budget, ...) before anything runs; the error names the field path
//! (`body.inertia_kg_m2.izz`), the offending value and the allowed range, and
//! [`TumSimCase::from_ron_str`] adds the file, line and column.

use std::path::Path;

use edl_atmos::{AtmosphereModel, WindPerturbation, WindProfile};
use edl_core::gravity::GravityModel;
use edl_core::limits::{Bounds, format_number};
use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::error::CaseError;
use edl_core::case_error::{case_from_path, case_from_ron};

/// A complete TumSim case.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TumSimCase {
    /// Short name of the case (reports, plots). Default: empty.
    #[serde(default)]
    pub name: String,
    /// Free text: provenance, assumptions. Default: empty.
    #[serde(default)]
    pub description: String,
    /// Shape and rotation of the Earth. Default: [`EarthModel::Wgs84`].
    #[serde(default)]
    pub earth: EarthModel,
    /// Gravitation model (ignored by [`EarthModel::Flat`], which has its own uniform field).
    /// Default: J2 with the WGS-84 constants (what NASA's check-cases use).
    #[serde(default = "default_gravity")]
    pub gravity: GravityModel,
    /// Atmosphere; rotates with the Earth. Default: US Standard Atmosphere 1976. A `Table` or
    /// `Sounding` file is read when the run starts, relative to `base_dir` of
    /// [`crate::run_in`] (and by [`TumSimCase::validate_in`]).
    #[serde(default)]
    pub atmosphere: AtmosphereModel,
    /// Wind relative to the ground, over altitude (edl-atmos [`WindProfile`]: components,
    /// speed and direction from, tables, soundings; a surface layer is referred to
    /// `stop.ground_altitude_m`). Default: none.
    #[serde(default)]
    pub wind: WindProfile,
    /// A factor on the wind speed and a rotation of its direction (studies disperse these).
    /// Default: none.
    #[serde(default)]
    pub wind_perturbation: WindPerturbation,
    /// Mass properties of the rigid body.
    pub body: Body,
    /// Aerodynamic model. Default: none (vacuum-like body).
    #[serde(default)]
    pub aero: AeroModel,
    /// Initial state.
    pub initial: Initial,
    /// When the run ends.
    pub stop: Stop,
    /// Integrator and tolerances. Default: DOP853, rtol 1e-10, atol 1e-10, no step limit.
    #[serde(default)]
    pub integrator: Integrator,
    /// Output sampling and summary requests.
    #[serde(default)]
    pub output: Output,
    /// Step and wall-clock budget of the run (default 2 000 000 steps, 120 s; see
    /// [`edl_core::budget`]).
    #[serde(default)]
    pub budget: edl_core::budget::RunBudget,
    /// Outward normal of the parachute bay, a direction in body axes (normalised; any
    /// length in [`limits::BAY_NORMAL_LENGTH`]). Default `[-1, 0, 0]`: the base. The trajectory
    /// column `bay_flow_angle_deg` is its angle to the air-relative flow ([`crate::output`]).
    #[serde(default = "default_bay_normal")]
    pub bay_normal_body: [f64; 3],
}

/// The base of the body, −x: where the parachute bay of a nose cone opens.
pub const DEFAULT_BAY_NORMAL_BODY: [f64; 3] = [-1.0, 0.0, 0.0];

fn default_bay_normal() -> [f64; 3] {
    DEFAULT_BAY_NORMAL_BODY
}

fn default_gravity() -> GravityModel {
    GravityModel::j2_wgs84()
}

/// Shape and rotation of the Earth.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum EarthModel {
    /// WGS-84 ellipsoid rotating at ω = 7.292115e-5 rad/s; ECI and ECEF coincide at t = 0.
    #[default]
    Wgs84,
    /// A sphere of the given radius, rotating at `rotation_rad_s` about +z (0: non-rotating).
    /// Geodetic and geocentric latitude coincide.
    Spherical {
        /// Radius \[m\].
        radius_m: f64,
        /// Rotation rate \[rad/s\] (WGS-84: 7.292115e-5; 0 for a non-rotating Earth).
        rotation_rad_s: f64,
    },
    /// Flat, non-rotating ground with a uniform gravity field (tests, short drops). The inertial
    /// frame is the local NED frame at the initial latitude/longitude on the ground; latitude and
    /// longitude are reported through an equirectangular mapping on a 6 371 km sphere.
    Flat {
        /// Uniform gravitational acceleration along local down \[m/s²\].
        gravity_m_s2: f64,
    },
}

/// Mass properties. The body axes are x forward, y right, z down; the origin is the centre of
/// gravity.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Mass \[kg\], > 0.
    pub mass_kg: f64,
    /// Inertia tensor about the centre of gravity, body axes.
    pub inertia_kg_m2: Inertia,
}

/// Moments and products of inertia about the centre of gravity in body axes \[kg·m²\].
///
/// Products follow the aircraft convention: `ixy` = ∫ x y dm, so the tensor is
/// `[\[ixx, -ixy, -ixz\], \[-ixy, iyy, -iyz\], \[-ixz, -iyz, izz\]]`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// Moment of inertia about body x \[kg·m²\].
    pub ixx: f64,
    /// Moment of inertia about body y \[kg·m²\].
    pub iyy: f64,
    /// Moment of inertia about body z \[kg·m²\].
    pub izz: f64,
    /// Product ∫ x y dm \[kg·m²\]. Default 0.
    #[serde(default)]
    pub ixy: f64,
    /// Product ∫ x z dm \[kg·m²\]. Default 0.
    #[serde(default)]
    pub ixz: f64,
    /// Product ∫ y z dm \[kg·m²\]. Default 0.
    #[serde(default)]
    pub iyz: f64,
}

impl Inertia {
    /// The inertia tensor (with the minus signs on the products).
    pub fn tensor(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.ixx, -self.ixy, -self.ixz, -self.ixy, self.iyy, -self.iyz, -self.ixz, -self.iyz,
            self.izz,
        )
    }
}

/// A point in body axes relative to the centre of gravity \[m\].
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct BodyPoint {
    /// Along body x (forward) \[m\].
    #[serde(default)]
    pub x_m: f64,
    /// Along body y (right) \[m\].
    #[serde(default)]
    pub y_m: f64,
    /// Along body z (down) \[m\].
    #[serde(default)]
    pub z_m: f64,
}

/// An aerodynamic coefficient as a function of Mach number M and total angle of attack α_t.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Coefficient {
    /// The same value everywhere.
    Constant(f64),
    /// Bilinear table over Mach (rows) and α_t in degrees (columns), clamped outside;
    /// `values[i * alpha_total_deg.len() + j]` = `c(mach[i], alpha_total_deg[j])`. When the α_t
    /// breakpoints start at 0 (end at 180), the first (last) interval is interpolated
    /// quadratically in α_t with zero slope at 0 (180): the coefficient is then a smooth even
    /// function of the angle of attack there, as it physically is, instead of having a kink.
    Table {
        /// Mach breakpoints, strictly increasing.
        mach: Vec<f64>,
        /// Total angle of attack breakpoints \[deg\], strictly increasing.
        alpha_total_deg: Vec<f64>,
        /// Row-major values.
        values: Vec<f64>,
    },
    /// The paper's series in ε = sin α_t (eqs. 13-15): c = c0(M) + c2(M) ε² + c4(M) ε⁴, each term
    /// linear in Mach between the breakpoints and clamped outside. Empty `c2`/`c4` mean zero.
    Series {
        /// Mach breakpoints, strictly increasing.
        mach: Vec<f64>,
        /// Constant term per Mach breakpoint.
        c0: Vec<f64>,
        /// ε² term per Mach breakpoint (or empty).
        #[serde(default)]
        c2: Vec<f64>,
        /// ε⁴ term per Mach breakpoint (or empty).
        #[serde(default)]
        c4: Vec<f64>,
    },
}

impl Default for Coefficient {
    fn default() -> Self {
        Coefficient::Constant(0.0)
    }
}

/// The aerodynamic model.
///
/// Damping terms use the body rates relative to the atmosphere (the inertial rates minus the
/// Earth's rotation, in body axes), since the air rotates with the Earth. The airspeed V is the
/// speed relative to the local air (Earth rotation and wind removed). Every term is written so
/// that V → 0 gives zero force and moment (no division by V).
// A configuration value, read once: the size difference of the variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum AeroModel {
    /// No aerodynamic force or moment.
    #[default]
    None,
    /// Drag only, opposite the air-relative velocity: F = −q̄ S C_D v̂ (a sphere: NESC cases).
    Drag {
        /// Reference area S \[m²\].
        reference_area_m2: f64,
        /// Drag coefficient C_D(M, α_t).
        cd: Coefficient,
    },
    /// Axisymmetric body, the paper's eqs. 10-18 with A the reference area and d the
    /// reference diameter:
    /// X = −q̄ A C_X; Y = q̄ A \[−C_Zα v/V + C_Ypα (p d / 2V)(w/V)\];
    /// Z = q̄ A \[−C_Zα w/V − C_Ypα (p d / 2V)(v/V)\];
    /// L = q̄ A d \[C_l + C_lp p d / 2V\]; M = q̄ A d \[C_mα w/V + C_mq q d / 2V\];
    /// N = q̄ A d \[−C_mα v/V + C_mq r d / 2V\]; (u, v, w) the air-relative velocity in body axes.
    Axisymmetric {
        /// Reference area A \[m²\].
        reference_area_m2: f64,
        /// Reference diameter d \[m\].
        reference_diameter_m: f64,
        /// Moment reference point relative to the centre of gravity, body axes. Default 0.
        #[serde(default)]
        moment_reference_from_cg_m: BodyPoint,
        /// Axial force coefficient C_X (positive: force towards −x).
        cx: Coefficient,
        /// Normal force coefficient C_Zα (per unit v/V, w/V).
        cz_alpha: Coefficient,
        /// Magnus force coefficient C_Ypα. Default 0.
        #[serde(default)]
        cyp_alpha: Coefficient,
        /// Rolling moment coefficient C_l. Default 0.
        #[serde(default)]
        cl: Coefficient,
        /// Roll damping C_lp \[per rad\]. Default 0.
        #[serde(default)]
        clp: Coefficient,
        /// Pitching moment coefficient C_mα (per unit w/V; negative is statically stable).
        cm_alpha: Coefficient,
        /// Pitch damping C_mq \[per rad\]. Default 0.
        #[serde(default)]
        cmq: Coefficient,
    },
    /// General body-axis model (the NESC brick): F = q̄ S (C_X, C_Y, C_Z) along +x, +y, +z;
    /// L = q̄ S b \[C_l + C_lp p b/2V + C_lr r b/2V\]; M = q̄ S c̄ \[C_m + C_mq q c̄/2V\];
    /// N = q̄ S b \[C_n + C_np p b/2V + C_nr r b/2V\]. Static coefficients are functions of Mach
    /// and total angle of attack.
    BodyAxis {
        /// Reference area S \[m²\].
        reference_area_m2: f64,
        /// Reference span b \[m\] (roll and yaw).
        span_m: f64,
        /// Reference chord c̄ \[m\] (pitch).
        chord_m: f64,
        /// Moment reference point relative to the centre of gravity, body axes. Default 0.
        #[serde(default)]
        moment_reference_from_cg_m: BodyPoint,
        /// Body-x force coefficient (positive forward). Default 0.
        #[serde(default)]
        cx: Coefficient,
        /// Body-y force coefficient. Default 0.
        #[serde(default)]
        cy: Coefficient,
        /// Body-z force coefficient. Default 0.
        #[serde(default)]
        cz: Coefficient,
        /// Rolling moment coefficient. Default 0.
        #[serde(default)]
        cl: Coefficient,
        /// Pitching moment coefficient. Default 0.
        #[serde(default)]
        cm: Coefficient,
        /// Yawing moment coefficient. Default 0.
        #[serde(default)]
        cn: Coefficient,
        /// Roll damping ∂C_l/∂(p b/2V) \[per rad\]. Default 0.
        #[serde(default)]
        clp: Coefficient,
        /// ∂C_l/∂(r b/2V) \[per rad\]. Default 0.
        #[serde(default)]
        clr: Coefficient,
        /// Pitch damping ∂C_m/∂(q c̄/2V) \[per rad\]. Default 0.
        #[serde(default)]
        cmq: Coefficient,
        /// ∂C_n/∂(p b/2V) \[per rad\]. Default 0.
        #[serde(default)]
        cnp: Coefficient,
        /// Yaw damping ∂C_n/∂(r b/2V) \[per rad\]. Default 0.
        #[serde(default)]
        cnr: Coefficient,
    },
}

/// Initial state: geodetic position, Earth-relative velocity in local NED, 3-2-1 Euler angles
/// of the body relative to local NED, and body rates with respect to inertial space.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Geodetic latitude \[deg\], in \[−90, 90\].
    pub latitude_deg: f64,
    /// Longitude \[deg\].
    pub longitude_deg: f64,
    /// Height above the reference surface \[m\].
    pub altitude_m: f64,
    /// Earth-relative velocity, north \[m/s\]. Default 0.
    #[serde(default)]
    pub velocity_north_m_s: f64,
    /// Earth-relative velocity, east \[m/s\]. Default 0.
    #[serde(default)]
    pub velocity_east_m_s: f64,
    /// Earth-relative velocity, down \[m/s\]. Default 0.
    #[serde(default)]
    pub velocity_down_m_s: f64,
    /// Yaw ψ \[deg\]. Default 0.
    #[serde(default)]
    pub yaw_deg: f64,
    /// Pitch θ \[deg\], in \[−90, 90\]. Default 0.
    #[serde(default)]
    pub pitch_deg: f64,
    /// Roll φ \[deg\]. Default 0.
    #[serde(default)]
    pub roll_deg: f64,
    /// Roll rate p with respect to inertial space, body axes \[deg/s\]. Default 0.
    #[serde(default)]
    pub p_deg_s: f64,
    /// Pitch rate q with respect to inertial space, body axes \[deg/s\]. Default 0.
    #[serde(default)]
    pub q_deg_s: f64,
    /// Yaw rate r with respect to inertial space, body axes \[deg/s\]. Default 0.
    #[serde(default)]
    pub r_deg_s: f64,
}

/// End conditions. The run ends at the first of: ground impact, falling through
/// `stop_altitude_m`, `stop_mach_below` or `stop_dynamic_pressure_below_Pa`, the attitude
/// condition `stop_attitude` held for its time, `end_time_s`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Stop {
    /// Simulated time at which the run ends \[s\], > 0.
    pub end_time_s: f64,
    /// Height of the ground above the reference surface \[m\]; impact ends the run. Default 0.
    #[serde(default)]
    pub ground_altitude_m: f64,
    /// Optional altitude \[m\] at which the run ends when falling through it. Default none.
    #[serde(default)]
    pub stop_altitude_m: Option<f64>,
    /// Optional Mach number at which the run ends when falling through it (a downward
    /// crossing after the start, as ParSim's `MachBelow`). Default none.
    #[serde(default)]
    pub stop_mach_below: Option<f64>,
    /// Optional dynamic pressure \[Pa\] at which the run ends when falling through it (a
    /// downward crossing after the start, as ParSim's `DynamicPressureBelow`). Default none.
    #[serde(default, rename = "stop_dynamic_pressure_below_Pa")]
    pub stop_dynamic_pressure_below_pa: Option<f64>,
    /// Optional attitude condition ([`AttitudeHold`]): the run ends when the parachute bay has
    /// faced away from the flow for a stated time. Default none.
    #[serde(default)]
    pub stop_attitude: Option<AttitudeHold>,
}

/// An attitude condition held for a time, as a deployment sensor would decide: the angle
/// between the parachute bay's outward normal (`bay_normal_body`) and the air-relative flow
/// (the column `bay_flow_angle_deg`, [`crate::output`]) at or below `max_bay_flow_angle_deg`,
/// and, when `armed_below_altitude_m` is given, the altitude at or below it, both without a
/// break for `hold_s`. The start of the condition is located on the dense output to 1e-10 s
/// ([`edl_ode::HeldCondition`]); a condition already met at the start has held since t = 0.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AttitudeHold {
    /// Largest bay–flow angle \[deg\], (0, 180].
    pub max_bay_flow_angle_deg: f64,
    /// How long the condition must hold without a break \[s\], [0, 1e4].
    #[serde(default)]
    pub hold_s: f64,
    /// The condition counts only at or below this altitude \[m\] (the sensor is armed there).
    /// Default: everywhere.
    #[serde(default)]
    pub armed_below_altitude_m: Option<f64>,
}

/// Integrator choice (edl-ode). Tolerances are applied to every state component (ECI
/// position \[m\], ECI velocity \[m/s\], quaternion \[-\], body rates \[rad/s\]).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Integrator {
    /// Dormand-Prince 8(5,3) with 7th-order dense output.
    Dop853 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step \[s\]; none: unlimited.
        #[serde(default)]
        max_step_s: Option<f64>,
    },
    /// Dormand-Prince 5(4) with 4th-order dense output.
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step \[s\]; none: unlimited.
        #[serde(default)]
        max_step_s: Option<f64>,
    },
    /// Classical fixed-step Runge-Kutta 4.
    Rk4 {
        /// Step \[s\].
        step_s: f64,
    },
}

/// Default tolerances: DOP853 with rtol = atol = 1e-10.
pub const DEFAULT_RTOL: f64 = 1e-10;
/// Default absolute tolerance.
pub const DEFAULT_ATOL: f64 = 1e-10;

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Dop853 {
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
            max_step_s: None,
        }
    }
}

/// Output sampling and summary requests.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Trajectory sample interval \[s\] (times i · step from the start). Default 0.1 s.
    #[serde(default = "default_output_step")]
    pub output_step_s: f64,
    /// Time windows in which the summary reports the dominant oscillation frequency.
    #[serde(default)]
    pub oscillation_windows: Vec<OscillationWindow>,
    /// Altitudes \[m\] at which the state is recorded when falling through them (e.g. the
    /// drogue deployment altitude). Default none.
    #[serde(default)]
    pub report_altitudes_m: Vec<f64>,
}

fn default_output_step() -> f64 {
    0.1
}

impl Default for Output {
    fn default() -> Self {
        Output {
            output_step_s: default_output_step(),
            oscillation_windows: Vec::new(),
            report_altitudes_m: Vec::new(),
        }
    }
}

/// A time window for the oscillation-frequency analysis.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OscillationWindow {
    /// Window start \[s\].
    pub start_s: f64,
    /// Window end \[s\].
    pub end_s: f64,
    /// Trajectory column analysed. Default `q_deg_s` (pitch rate: signed, so its fundamental
    /// is the attitude oscillation's, unlike α_t which is rectified).
    #[serde(default = "default_window_column")]
    pub column: String,
}

fn default_window_column() -> String {
    "q_deg_s".to_string()
}

// ------------------------------------------------------------------------------------------
// Parsing and validation
// ------------------------------------------------------------------------------------------

impl TumSimCase {
    /// Parses a RON case (starting `TumSimCase(`) and validates it. `file_name` is only used in
    /// error messages. Errors carry the file, line, column and field.
    pub fn from_ron_str(text: &str, file_name: &str) -> Result<Self, CaseError> {
        case_from_ron(text, file_name, Self::validate)
    }

    /// [`TumSimCase::from_ron_str`], then the files the case names are read relative to
    /// `base_dir` and checked ([`TumSimCase::validate_in`]); a bad file is located at its field
    /// in the text (the sounding file's own line is in the message).
    pub fn from_ron_str_in(
        text: &str,
        file_name: &str,
        base_dir: Option<&Path>,
    ) -> Result<Self, CaseError> {
        case_from_ron(text, file_name, |case: &Self| case.validate_in(base_dir))
    }

    /// Reads, parses and validates a case file, with its files relative to its folder (see
    /// [`TumSimCase::from_ron_str_in`]).
    pub fn from_path(path: &Path) -> Result<Self, CaseError> {
        case_from_path(path, |case: &Self, base_dir| case.validate_in(base_dir))
    }

    /// Serialises the case as RON (pretty), starting `TumSimCase(`.
    pub fn to_ron_string(&self) -> Result<String, CaseError> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default().struct_names(true))
            .map_err(|e| CaseError::Io {
                file: String::new(),
                message: e.to_string(),
            })
    }

    /// Rejects impossible inputs before anything runs: every number outside its allowed range
    /// (the constants of [`limits`], listed in the crate documentation), and the cross-field
    /// rules (a start below the ground, an inertia tensor no rigid body has, an output grid or
    /// an RK4 step count over its budget). The error names the field path, the value and the
    /// allowed range.
    pub fn validate(&self) -> Result<(), CaseError> {
        use limits::*;
        match self.earth {
            EarthModel::Wgs84 => {}
            EarthModel::Spherical {
                radius_m,
                rotation_rad_s,
            } => {
                within("earth.radius_m", radius_m, PLANET_RADIUS)?;
                within("earth.rotation_rad_s", rotation_rad_s, ROTATION)?;
            }
            EarthModel::Flat { gravity_m_s2 } => {
                within("earth.gravity_m_s2", gravity_m_s2, FLAT_GRAVITY)?;
            }
        }
        match self.gravity {
            GravityModel::PointMass { mu_m3_s2 } => within("gravity.mu_m3_s2", mu_m3_s2, MU)?,
            GravityModel::J2 {
                mu_m3_s2,
                j2,
                radius_m,
            } => {
                within("gravity.mu_m3_s2", mu_m3_s2, MU)?;
                within("gravity.j2", j2, J2)?;
                within("gravity.radius_m", radius_m, PLANET_RADIUS)?;
            }
            GravityModel::Wgs84Normal => {}
            other => {
                return Err(CaseError::invalid(
                    "gravity",
                    format!("{other:?}"),
                    "is not a gravity model this version of edl-tumsim supports",
                ));
            }
        }
        // A sounding file is read when the run starts (relative to the case's folder with
        // `run_in`, to the working directory with `run`); the other models are checked here.
        match &self.atmosphere {
            AtmosphereModel::Table { path } | AtmosphereModel::Sounding { path, .. }
                if path.trim().is_empty() =>
            {
                return Err(CaseError::invalid(
                    "atmosphere.path",
                    format!("{path:?}"),
                    "is empty",
                ));
            }
            AtmosphereModel::Table { .. } => {}
            AtmosphereModel::Sounding {
                blending_height_m, ..
            } => within(
                "atmosphere.blending_height_m",
                *blending_height_m,
                edl_atmos::blended::BLENDING_HEIGHT_BOUNDS,
            )?,
            other => other
                .validate()
                .map_err(|e| atmos_error("atmosphere", &format!("{other:?}"), &e))?,
        }
        self.wind
            .validate()
            .map_err(|e| atmos_error("wind", &format!("{:?}", self.wind), &e))?;
        self.wind_perturbation.validate().map_err(|e| {
            atmos_error(
                "wind_perturbation",
                &format!("{:?}", self.wind_perturbation),
                &e,
            )
        })?;
        within("body.mass_kg", self.body.mass_kg, MASS)?;
        validate_inertia(&self.body.inertia_kg_m2)?;
        validate_aero(&self.aero)?;
        let i = &self.initial;
        for (name, v, bounds) in [
            ("initial.latitude_deg", i.latitude_deg, LATITUDE),
            ("initial.longitude_deg", i.longitude_deg, ANGLE),
            ("initial.altitude_m", i.altitude_m, ALTITUDE),
            ("initial.velocity_north_m_s", i.velocity_north_m_s, VELOCITY),
            ("initial.velocity_east_m_s", i.velocity_east_m_s, VELOCITY),
            ("initial.velocity_down_m_s", i.velocity_down_m_s, VELOCITY),
            ("initial.yaw_deg", i.yaw_deg, ANGLE),
            ("initial.pitch_deg", i.pitch_deg, PITCH),
            ("initial.roll_deg", i.roll_deg, ANGLE),
            ("initial.p_deg_s", i.p_deg_s, RATE),
            ("initial.q_deg_s", i.q_deg_s, RATE),
            ("initial.r_deg_s", i.r_deg_s, RATE),
        ] {
            within(name, v, bounds)?;
        }
        let speed = (i.velocity_north_m_s.powi(2)
            + i.velocity_east_m_s.powi(2)
            + i.velocity_down_m_s.powi(2))
        .sqrt();
        if speed > SPEED_MAX_M_S {
            return Err(CaseError::invalid(
                "initial",
                format!(
                    "(velocity_north_m_s: {}, velocity_east_m_s: {}, velocity_down_m_s: {})",
                    format_number(i.velocity_north_m_s),
                    format_number(i.velocity_east_m_s),
                    format_number(i.velocity_down_m_s)
                ),
                &format!(
                    "gives the initial speed {} m/s: it must not exceed {} m/s",
                    format_number(speed),
                    format_number(SPEED_MAX_M_S)
                ),
            ));
        }
        let s = &self.stop;
        within("stop.end_time_s", s.end_time_s, END_TIME)?;
        within(
            "stop.ground_altitude_m",
            s.ground_altitude_m,
            GROUND_ALTITUDE,
        )?;
        if i.altitude_m < s.ground_altitude_m {
            return Err(invalid(
                "initial.altitude_m",
                i.altitude_m,
                &format!(
                    "starts below the ground (stop.ground_altitude_m = {})",
                    format_number(s.ground_altitude_m)
                ),
            ));
        }
        // A start on the ground is a launch (NESC case 9) only when climbing.
        if i.altitude_m < s.ground_altitude_m + MIN_HEIGHT_ABOVE_GROUND_M
            && i.velocity_down_m_s >= 0.0
        {
            return Err(invalid(
                "initial.altitude_m",
                i.altitude_m,
                &format!(
                    "must lie at least {} m above the ground (stop.ground_altitude_m = {}) unless \
                     the body climbs (velocity_down_m_s < 0)",
                    format_number(MIN_HEIGHT_ABOVE_GROUND_M),
                    format_number(s.ground_altitude_m)
                ),
            ));
        }
        if let Some(h) = s.stop_altitude_m {
            within("stop.stop_altitude_m", h, ALTITUDE)?;
        }
        if let Some(m) = s.stop_mach_below {
            within("stop.stop_mach_below", m, STOP_MACH)?;
        }
        if let Some(q) = s.stop_dynamic_pressure_below_pa {
            within(
                "stop.stop_dynamic_pressure_below_Pa",
                q,
                STOP_DYNAMIC_PRESSURE,
            )?;
        }
        if let Some(a) = &s.stop_attitude {
            within(
                "stop.stop_attitude.max_bay_flow_angle_deg",
                a.max_bay_flow_angle_deg,
                BAY_FLOW_ANGLE,
            )?;
            within("stop.stop_attitude.hold_s", a.hold_s, HOLD)?;
            if let Some(h) = a.armed_below_altitude_m {
                within("stop.stop_attitude.armed_below_altitude_m", h, ALTITUDE)?;
            }
        }
        // edl-atmos's US76 is an error outside −5 … 1000 km: the run would fail at the start
        // above it, or on the way down to a ground below it.
        // A sounding is US76 above its blending height (its bottom is checked by
        // `validate_in`, which reads it).
        if let AtmosphereModel::Us76 | AtmosphereModel::Sounding { .. } = self.atmosphere {
            if i.altitude_m > US76_TOP_M {
                return Err(invalid(
                    "initial.altitude_m",
                    i.altitude_m,
                    "lies above the 1e6 m top of the US76 atmosphere",
                ));
            }
            if s.ground_altitude_m < US76_BOTTOM_M && self.atmosphere == AtmosphereModel::Us76 {
                return Err(invalid(
                    "stop.ground_altitude_m",
                    s.ground_altitude_m,
                    "lies below the -5000 m bottom of the US76 atmosphere: the descent would \
                     leave the atmosphere before the impact",
                ));
            }
        }
        if let EarthModel::Flat { .. } = self.earth {
            if i.altitude_m > FLAT_TOP_M {
                return Err(invalid(
                    "initial.altitude_m",
                    i.altitude_m,
                    "a flat Earth is only meant for heights up to 1e6 m",
                ));
            }
        }
        match self.integrator {
            Integrator::Dop853 {
                rtol,
                atol,
                max_step_s,
            }
            | Integrator::Dopri5 {
                rtol,
                atol,
                max_step_s,
            } => {
                within("integrator.rtol", rtol, RTOL)?;
                within("integrator.atol", atol, ATOL)?;
                if let Some(h) = max_step_s {
                    within("integrator.max_step_s", h, STEP)?;
                }
            }
            Integrator::Rk4 { step_s } => {
                within("integrator.step_s", step_s, STEP)?;
                // A fixed step: the step count is known before the run.
                let steps = s.end_time_s / step_s;
                let budget = self.budget.max_steps as f64;
                if steps > budget {
                    return Err(invalid(
                        "integrator.step_s",
                        step_s,
                        &format!(
                            "needs {} steps to stop.end_time_s = {} s, more than budget.max_steps = {}",
                            format_number(steps.ceil()),
                            format_number(s.end_time_s),
                            format_number(budget)
                        ),
                    ));
                }
            }
        }
        let o = &self.output;
        within("output.output_step_s", o.output_step_s, STEP)?;
        // The run's own count (grid samples t = i·dt ≤ end_time_s, the initial and the final
        // state), against the run's own limit.
        let samples = (s.end_time_s / o.output_step_s).floor() + 2.0;
        if samples > crate::MAX_TRAJECTORY_SAMPLES as f64 {
            return Err(invalid(
                "output.output_step_s",
                o.output_step_s,
                &format!(
                    "must be at least stop.end_time_s / {} = {} s: the trajectory's size budget \
                     is {} samples",
                    format_number(crate::MAX_TRAJECTORY_SAMPLES as f64),
                    format_number(s.end_time_s / crate::MAX_TRAJECTORY_SAMPLES as f64),
                    format_number(crate::MAX_TRAJECTORY_SAMPLES as f64)
                ),
            ));
        }
        for (k, w) in o.oscillation_windows.iter().enumerate() {
            within(
                &format!("output.oscillation_windows[{k}].start_s"),
                w.start_s,
                WINDOW_TIME,
            )?;
            within(
                &format!("output.oscillation_windows[{k}].end_s"),
                w.end_s,
                WINDOW_TIME,
            )?;
            if w.end_s <= w.start_s {
                return Err(invalid(
                    &format!("output.oscillation_windows[{k}].end_s"),
                    w.end_s,
                    &format!("must be after start_s = {}", format_number(w.start_s)),
                ));
            }
            if !crate::output::COLUMNS.contains(&w.column.as_str()) {
                return Err(CaseError::invalid(
                    format!("output.oscillation_windows[{k}].column"),
                    w.column.clone(),
                    "is not a trajectory column",
                ));
            }
        }
        for (k, h) in o.report_altitudes_m.iter().enumerate() {
            within(&format!("output.report_altitudes_m[{k}]"), *h, ALTITUDE)?;
        }
        validate_bay_normal("bay_normal_body", &self.bay_normal_body)?;
        self.budget
            .check()
            .map_err(|(field, value, reason)| invalid(&format!("budget.{field}"), value, &reason))
    }

    /// [`TumSimCase::validate`], then what needs the case file's folder: a `Table` sounding is
    /// read (relative to `base_dir`, as [`crate::run_in`] reads it) and checked, so that a
    /// missing or bad sounding is an input error before the run (`atmosphere.path`) rather than
    /// a [`crate::SimError::AtmosphereSetup`] when it starts.
    pub fn validate_in(&self, base_dir: Option<&Path>) -> Result<(), CaseError> {
        self.validate()?;
        // One set of files: a sounding serving as atmosphere and wind is read once.
        let mut files = edl_atmos::SoundingFiles::new();
        if let AtmosphereModel::Table { path } | AtmosphereModel::Sounding { path, .. } =
            &self.atmosphere
        {
            let loaded = self
                .atmosphere
                .load_with(base_dir, &mut files)
                .map_err(|e| {
                    CaseError::invalid("atmosphere.path", format!("{path:?}"), &e.to_string())
                })?;
            if let edl_atmos::LoadedAtmosphere::Sounding(a) = &loaded {
                let (bottom, _) = a.sounding_range_m();
                if self.stop.ground_altitude_m < bottom {
                    return Err(invalid(
                        "stop.ground_altitude_m",
                        self.stop.ground_altitude_m,
                        &format!(
                            "lies below the lowest level of the sounding {path:?} ({} m): the \
                             descent would leave the atmosphere before the impact",
                            format_number(bottom)
                        ),
                    ));
                }
            }
        }
        if let Some(path) = self.wind.sounding_path() {
            self.wind
                .load_with(base_dir, &self.wind_perturbation, &mut files)
                .map_err(|e| {
                    CaseError::invalid("wind.path", format!("{path:?}"), &e.to_string())
                })?;
        }
        Ok(())
    }
}

/// Rejects a bay normal (at `field`) with a non-finite component or a length outside
/// [`limits::BAY_NORMAL_LENGTH`] (a zero vector has no direction).
pub fn validate_bay_normal(field: &str, n: &[f64; 3]) -> Result<(), CaseError> {
    let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    limits::BAY_NORMAL_LENGTH.check(length).map_err(|reason| {
        CaseError::invalid(field, format!("{n:?}"), &format!("its length {reason}"))
    })
}

/// The allowed range of every number of a TumSim case (DESIGN.md §5): physically generous,
/// finite, and narrow enough that no arithmetic of the run overflows, underflows into a hang or
/// makes a NaN. Listed with the fields in the crate documentation.
pub mod limits {
    use edl_core::limits::Bounds;

    /// `earth.radius_m` of `Spherical`, `gravity.radius_m` of `J2`: Ceres to beyond Jupiter.
    pub const PLANET_RADIUS: Bounds = Bounds::closed(1e5, 1e8, "m");
    /// `earth.rotation_rad_s` (Earth 7.29e-5, Jupiter 1.76e-4).
    pub const ROTATION: Bounds = Bounds::closed(-0.01, 0.01, "rad/s");
    /// `earth.gravity_m_s2` of `Flat` (0: no gravity).
    pub const FLAT_GRAVITY: Bounds = Bounds::closed(0.0, 100.0, "m/s²");
    /// `gravity.mu_m3_s2`: Ceres (6.3e10) to Jupiter (1.3e17).
    pub const MU: Bounds = Bounds::closed(1e9, 1e18, "m³/s²");
    /// `gravity.j2` (Earth 1.08e-3, Jupiter 1.47e-2).
    pub const J2: Bounds = Bounds::closed(-0.1, 0.1, "");
    /// Length of `bay_normal_body` (normalised before use).
    pub const BAY_NORMAL_LENGTH: Bounds = Bounds::closed(1e-3, 1e3, "");
    /// `body.mass_kg`.
    pub const MASS: Bounds = Bounds::closed(1e-3, 1e6, "kg");
    /// `body.inertia_kg_m2.ixx`, `iyy`, `izz`.
    pub const MOMENT_OF_INERTIA: Bounds = Bounds::closed(1e-10, 1e10, "kg·m²");
    /// `body.inertia_kg_m2.ixy`, `ixz`, `iyz`.
    pub const PRODUCT_OF_INERTIA: Bounds = Bounds::closed(-1e10, 1e10, "kg·m²");
    /// Largest ratio of the largest to the smallest principal moment (a thin rod of length
    /// 1000 diameters has about 1e6/1.5).
    pub const MAX_INERTIA_CONDITION: f64 = 1e6;
    /// `aero.reference_area_m2`.
    pub const REFERENCE_AREA: Bounds = Bounds::closed(1e-6, 1e4, "m²");
    /// `aero.reference_diameter_m`, `span_m`, `chord_m`.
    pub const REFERENCE_LENGTH: Bounds = Bounds::closed(1e-4, 1e3, "m");
    /// Each component of `aero.moment_reference_from_cg_m`.
    pub const MOMENT_REFERENCE: Bounds = Bounds::closed(-1e3, 1e3, "m");
    /// Every aerodynamic coefficient value (constants, table values, series terms).
    pub const COEFFICIENT: Bounds = Bounds::closed(-1e4, 1e4, "");
    /// Mach breakpoints of coefficient tables.
    pub const MACH: Bounds = Bounds::closed(0.0, 200.0, "");
    /// Total-angle-of-attack breakpoints of coefficient tables.
    pub const ALPHA_TOTAL: Bounds = Bounds::closed(0.0, 180.0, "deg");
    /// `initial.latitude_deg`.
    pub const LATITUDE: Bounds = Bounds::closed(-90.0, 90.0, "deg");
    /// `initial.pitch_deg`.
    pub const PITCH: Bounds = Bounds::closed(-90.0, 90.0, "deg");
    /// `initial.longitude_deg`, `yaw_deg`, `roll_deg`.
    pub const ANGLE: Bounds = Bounds::closed(-360.0, 360.0, "deg");
    /// `initial.altitude_m`, `stop.stop_altitude_m`, `stop.stop_attitude.armed_below_altitude_m`,
    /// `output.report_altitudes_m`.
    pub const ALTITUDE: Bounds = Bounds::closed(-2e4, 1e7, "m");
    /// `stop.stop_mach_below` (ParSim's `MachBelow` range).
    pub const STOP_MACH: Bounds = Bounds::above(0.0, 200.0, "");
    /// `stop.stop_dynamic_pressure_below_Pa` (ParSim's `DynamicPressureBelow` range).
    pub const STOP_DYNAMIC_PRESSURE: Bounds = Bounds::above(0.0, 1e8, "Pa");
    /// `stop.stop_attitude.max_bay_flow_angle_deg`.
    pub const BAY_FLOW_ANGLE: Bounds = Bounds::above(0.0, 180.0, "deg");
    /// `stop.stop_attitude.hold_s`.
    pub const HOLD: Bounds = Bounds::closed(0.0, 1e4, "s");
    /// The highest start of a `Flat` Earth case \[m\].
    pub const FLAT_TOP_M: f64 = 1e6;
    /// The top of US76 \[m\] (`initial.altitude_m` with `atmosphere: Us76`).
    pub const US76_TOP_M: f64 = 1e6;
    /// The bottom of US76 \[m\] (`stop.ground_altitude_m` with `atmosphere: Us76`).
    pub const US76_BOTTOM_M: f64 = -5e3;
    /// The smallest start height above the ground \[m\] of a body that does not climb: such a
    /// start on the ground is not a case (the impact could not be located from it and the body
    /// fell through the ground).
    pub const MIN_HEIGHT_ABOVE_GROUND_M: f64 = 1e-3;
    /// `stop.ground_altitude_m`.
    pub const GROUND_ALTITUDE: Bounds = Bounds::closed(-2e4, 1e5, "m");
    /// Each initial velocity component.
    pub const VELOCITY: Bounds = Bounds::closed(-3e4, 3e4, "m/s");
    /// The largest initial speed |v| \[m/s\].
    pub const SPEED_MAX_M_S: f64 = 3e4;
    /// `initial.p_deg_s`, `q_deg_s`, `r_deg_s` (1e5 deg/s is 280 revolutions a second).
    pub const RATE: Bounds = Bounds::closed(-1e5, 1e5, "deg/s");
    /// `stop.end_time_s`.
    pub const END_TIME: Bounds = Bounds::closed(1e-3, 1e6, "s");
    /// `integrator.rtol`.
    pub const RTOL: Bounds = Bounds::closed(1e-14, 0.1, "");
    /// `integrator.atol`.
    pub const ATOL: Bounds = Bounds::closed(1e-14, 10.0, "");
    /// `integrator.max_step_s`, `Rk4(step_s:)`, `output.output_step_s`.
    pub const STEP: Bounds = Bounds::closed(1e-6, 1e4, "s");
    /// `output.oscillation_windows[].start_s`, `end_s`.
    pub const WINDOW_TIME: Bounds = Bounds::closed(0.0, 1e6, "s");
}

fn invalid(field: &str, value: f64, reason: &str) -> CaseError {
    CaseError::invalid(field, value, reason)
}

/// `v` must lie in `bounds`; the error states the range.
fn within(field: &str, v: f64, bounds: Bounds) -> Result<(), CaseError> {
    bounds.check(v).map_err(|reason| invalid(field, v, &reason))
}

/// [`within`] for element `k` of the list `field`: the path `field[k]` is formatted only for
/// an error (validation runs before every run, and a coefficient table has hundreds of values).
fn within_element(field: &str, k: usize, v: f64, bounds: Bounds) -> Result<(), CaseError> {
    bounds
        .check(v)
        .map_err(|reason| invalid(&format!("{field}[{k}]"), v, &reason))
}

/// An edl-atmos validation error as a case error under `prefix` (`atmosphere`, `wind`).
fn atmos_error(prefix: &str, whole: &str, e: &edl_atmos::AtmosError) -> CaseError {
    match e.parameter() {
        Some((field, value, reason)) => {
            CaseError::invalid(format!("{prefix}.{field}"), value, &reason)
        }
        None => CaseError::invalid(prefix.to_string(), whole.to_string(), &e.to_string()),
    }
}

fn validate_inertia(i: &Inertia) -> Result<(), CaseError> {
    use limits::{MAX_INERTIA_CONDITION, MOMENT_OF_INERTIA, PRODUCT_OF_INERTIA};
    for (name, v, bounds) in [
        ("ixx", i.ixx, MOMENT_OF_INERTIA),
        ("iyy", i.iyy, MOMENT_OF_INERTIA),
        ("izz", i.izz, MOMENT_OF_INERTIA),
        ("ixy", i.ixy, PRODUCT_OF_INERTIA),
        ("ixz", i.ixz, PRODUCT_OF_INERTIA),
        ("iyz", i.iyz, PRODUCT_OF_INERTIA),
    ] {
        within(&format!("body.inertia_kg_m2.{name}"), v, bounds)?;
    }
    let eig = SymmetricEigen::new(i.tensor()).eigenvalues;
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    let moments = || {
        format!(
            "principal moments {}, {}, {} kg·m²",
            format_number(a),
            format_number(b),
            format_number(c)
        )
    };
    let value = || {
        format!(
            "(ixx: {}, iyy: {}, izz: {}, ixy: {}, ixz: {}, iyz: {})",
            format_number(i.ixx),
            format_number(i.iyy),
            format_number(i.izz),
            format_number(i.ixy),
            format_number(i.ixz),
            format_number(i.iyz)
        )
    };
    let largest = a.max(b).max(c);
    let smallest = a.min(b).min(c);
    if smallest <= 0.0 {
        return Err(CaseError::invalid(
            "body.inertia_kg_m2",
            value(),
            &format!("is not positive definite ({})", moments()),
        ));
    }
    // Triangle inequality of the principal moments (a real mass distribution).
    let slack = 1e-9 * largest;
    if a > b + c + slack || b > a + c + slack || c > a + b + slack {
        return Err(CaseError::invalid(
            "body.inertia_kg_m2",
            value(),
            &format!(
                "violates the triangle inequality ({}): no mass distribution has it",
                moments()
            ),
        ));
    }
    if largest / smallest > MAX_INERTIA_CONDITION {
        return Err(CaseError::invalid(
            "body.inertia_kg_m2",
            value(),
            &format!(
                "has a largest-to-smallest principal moment ratio of {}, above {} ({})",
                format_number(largest / smallest),
                format_number(MAX_INERTIA_CONDITION),
                moments()
            ),
        ));
    }
    Ok(())
}

fn validate_aero(a: &AeroModel) -> Result<(), CaseError> {
    use limits::{REFERENCE_AREA, REFERENCE_LENGTH};
    match a {
        AeroModel::None => {}
        AeroModel::Drag {
            reference_area_m2, ..
        } => within("aero.reference_area_m2", *reference_area_m2, REFERENCE_AREA)?,
        AeroModel::Axisymmetric {
            reference_area_m2,
            reference_diameter_m,
            moment_reference_from_cg_m,
            ..
        } => {
            within("aero.reference_area_m2", *reference_area_m2, REFERENCE_AREA)?;
            within(
                "aero.reference_diameter_m",
                *reference_diameter_m,
                REFERENCE_LENGTH,
            )?;
            validate_point(moment_reference_from_cg_m)?;
        }
        AeroModel::BodyAxis {
            reference_area_m2,
            span_m,
            chord_m,
            moment_reference_from_cg_m,
            ..
        } => {
            within("aero.reference_area_m2", *reference_area_m2, REFERENCE_AREA)?;
            within("aero.span_m", *span_m, REFERENCE_LENGTH)?;
            within("aero.chord_m", *chord_m, REFERENCE_LENGTH)?;
            validate_point(moment_reference_from_cg_m)?;
        }
    }
    // The coefficients, in declaration order: building the evaluator checks each one
    // (`validate_coefficient`) before it builds it.
    crate::aero::Aero::build(a).map(|_| ())
}

fn validate_point(p: &BodyPoint) -> Result<(), CaseError> {
    use limits::MOMENT_REFERENCE;
    within(
        "aero.moment_reference_from_cg_m.x_m",
        p.x_m,
        MOMENT_REFERENCE,
    )?;
    within(
        "aero.moment_reference_from_cg_m.y_m",
        p.y_m,
        MOMENT_REFERENCE,
    )?;
    within(
        "aero.moment_reference_from_cg_m.z_m",
        p.z_m,
        MOMENT_REFERENCE,
    )
}

fn strictly_increasing(field: &str, x: &[f64], bounds: Bounds) -> Result<(), CaseError> {
    if x.is_empty() {
        return Err(CaseError::invalid(
            field,
            "[]",
            "needs at least one breakpoint",
        ));
    }
    for (k, v) in x.iter().enumerate() {
        within_element(field, k, *v, bounds)?;
        if k > 0 && *v <= x[k - 1] {
            return Err(invalid(
                &format!("{field}[{k}]"),
                *v,
                &format!(
                    "breakpoints must be strictly increasing (the one before is {})",
                    format_number(x[k - 1])
                ),
            ));
        }
    }
    Ok(())
}

/// Rejects a coefficient outside [`limits::COEFFICIENT`] or whose tables are malformed
/// (breakpoints outside [`limits::MACH`] / [`limits::ALPHA_TOTAL`], not increasing, sizes that
/// do not match); `field` is its path.
pub(crate) fn validate_coefficient(field: &str, c: &Coefficient) -> Result<(), CaseError> {
    use limits::{ALPHA_TOTAL, COEFFICIENT, MACH};
    match c {
        Coefficient::Constant(v) => within(field, *v, COEFFICIENT),
        Coefficient::Table {
            mach,
            alpha_total_deg,
            values,
        } => {
            strictly_increasing(&format!("{field}.mach"), mach, MACH)?;
            strictly_increasing(
                &format!("{field}.alpha_total_deg"),
                alpha_total_deg,
                ALPHA_TOTAL,
            )?;
            if values.len() != mach.len() * alpha_total_deg.len() {
                return Err(CaseError::invalid(
                    format!("{field}.values"),
                    format!("{} values", values.len()),
                    &format!(
                        "needs mach.len() × alpha_total_deg.len() = {} values",
                        mach.len() * alpha_total_deg.len()
                    ),
                ));
            }
            let values_field = format!("{field}.values");
            for (k, v) in values.iter().enumerate() {
                within_element(&values_field, k, *v, COEFFICIENT)?;
            }
            Ok(())
        }
        Coefficient::Series { mach, c0, c2, c4 } => {
            strictly_increasing(&format!("{field}.mach"), mach, MACH)?;
            for (name, terms, optional) in [("c0", c0, false), ("c2", c2, true), ("c4", c4, true)] {
                let terms_field = format!("{field}.{name}");
                if optional && terms.is_empty() {
                    continue;
                }
                if terms.len() != mach.len() {
                    return Err(CaseError::invalid(
                        format!("{field}.{name}"),
                        format!("{} values", terms.len()),
                        &format!("needs one value per Mach breakpoint ({})", mach.len()),
                    ));
                }
                for (k, v) in terms.iter().enumerate() {
                    within_element(&terms_field, k, *v, COEFFICIENT)?;
                }
            }
            Ok(())
        }
    }
}
