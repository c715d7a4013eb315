//! The flight case file, `FlightCase(...)`: one body, one planet, one atmosphere and one wind
//! for both phases; the 6DOF phase in TumSim's types, the canopies in ParSim's.
//!
//! Every field and its range is listed in the crate documentation. [`FlightCase::validate`]
//! checks the flight's own rules (the planet both simulators share, a hand-off trigger the free
//! fall can stop on, the deployment limits) and then validates the two simulators' cases the
//! flight builds ([`crate::phases`]), naming the offending field by its path in the *flight*
//! file (`free_fall.body.mass_kg`, `stages[0].trigger`, `descent_body.drag`), so that
//! [`FlightCase::from_ron_str`] places it at its line and column.

use std::path::Path;

use edl_atmos::{AtmosphereModel, WindPerturbation, WindProfile};
use edl_core::case_error::{CaseError, case_from_path, case_from_ron};
use edl_core::limits::Bounds;
use edl_parsim::{Earth, EarthModel, Integration, LaunchSite, Stage, Trigger};
use edl_tumsim::case::{AeroModel, AttitudeHold, DEFAULT_BAY_NORMAL_BODY, Integrator};
use serde::{Deserialize, Serialize};

/// A complete flight: release, tumbling free fall (TumSim), hand-off, canopies (ParSim).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightCase {
    /// Short name (reports, plots). Default: empty.
    #[serde(default)]
    pub name: String,
    /// Free text: provenance, assumptions. Default: empty.
    #[serde(default)]
    pub description: String,
    /// The planet of both phases, ParSim's [`Earth`] (default: the non-rotating sphere).
    #[serde(default)]
    pub earth: Earth,
    /// The atmosphere of both phases (default US76; files relative to the case's folder).
    #[serde(default)]
    pub atmosphere: AtmosphereModel,
    /// The wind of both phases, relative to the ground (default none).
    #[serde(default)]
    pub wind: WindProfile,
    /// Speed factor and rotation of the wind (studies; default none).
    #[serde(default)]
    pub wind_perturbation: WindPerturbation,
    /// The launch site, from which north, east and the drift are measured (default: the
    /// ground point below the release).
    #[serde(default)]
    pub launch_site: Option<LaunchSite>,
    /// Altitude of the ground \[m\] (default 0).
    #[serde(default)]
    pub ground_altitude_m: f64,
    /// The 6DOF phase from release to the hand-off.
    pub free_fall: FreeFall,
    /// The body under the canopies (ParSim's [`edl_parsim::Body`]: diameter, nose radius,
    /// drag); its `mass_kg` is replaced by `free_fall.body.mass_kg` (one body, one mass).
    pub descent_body: edl_parsim::Body,
    /// The parachute stages in deployment order (at least one): the first one's trigger is
    /// the hand-off.
    pub stages: Vec<Stage>,
    /// Limits on the attitude at the hand-off (default: none, always passes).
    #[serde(default)]
    pub deployment_check: DeploymentCheck,
    /// ParSim's integrator and output settings for the canopy phases; `max_time_s` bounds
    /// the whole flight (default: the paper's).
    #[serde(default)]
    pub integration: Integration,
    /// Step and wall-clock budget of the whole flight (default 2 000 000 steps, 120 s).
    #[serde(default)]
    pub budget: edl_core::budget::RunBudget,
}

/// The 6DOF phase: TumSim's body, aerodynamics, initial state and integrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeFall {
    /// Mass and inertia ([`edl_tumsim::case::Body`]); the mass of the whole flight.
    pub body: edl_tumsim::case::Body,
    /// Aerodynamics ([`AeroModel`]; default none).
    #[serde(default)]
    pub aero: AeroModel,
    /// The state at release, t = 0 ([`edl_tumsim::case::Initial`]).
    pub initial: edl_tumsim::case::Initial,
    /// Integrator (default DOP853, rtol = atol = 1e-10).
    #[serde(default)]
    pub integrator: Integrator,
    /// Trajectory sample interval of the free fall \[s\] (default 0.1).
    #[serde(default = "default_output_step")]
    pub output_step_s: f64,
    /// The parachute bay's outward normal in body axes (default `[-1, 0, 0]`, the base).
    #[serde(default = "default_bay_normal")]
    pub bay_normal_body: [f64; 3],
    /// An attitude hand-off (TumSim's [`AttitudeHold`]): the free fall ends when the bay has
    /// faced away from the flow for the stated time, or at the first stage's trigger if that
    /// comes first (the back-up a deployment sensor has). Default none.
    #[serde(default)]
    pub attitude_handoff: Option<AttitudeHold>,
}

fn default_output_step() -> f64 {
    0.1
}

fn default_bay_normal() -> [f64; 3] {
    DEFAULT_BAY_NORMAL_BODY
}

/// Limits on the attitude at the hand-off; each given limit is a pass/fail check.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeploymentCheck {
    /// Largest angle between the bay normal and the air-relative flow \[deg\], (0, 180].
    #[serde(default)]
    pub max_bay_flow_angle_deg: Option<f64>,
    /// Largest body rate magnitude |ω| (inertial) \[deg/s\], (0, 1e5].
    #[serde(default)]
    pub max_rate_deg_s: Option<f64>,
}

/// Range of `deployment_check.max_bay_flow_angle_deg`.
pub const BAY_FLOW_ANGLE: Bounds = Bounds::above(0.0, 180.0, "deg");
/// Range of `descent_body.mass_kg`, ParSim's `body.mass_kg` range: the value is replaced by
/// `free_fall.body.mass_kg` (one body, one mass, with a warning), but a mass no body has is
/// still an input error.
pub const DESCENT_MASS: Bounds = Bounds::closed(1e-3, 1e6, "kg");
/// Range of `deployment_check.max_rate_deg_s`.
pub const RATE: Bounds = Bounds::above(0.0, 1e5, "deg/s");

impl FlightCase {
    /// Parses a RON case (starting `FlightCase(`) and validates it; errors carry the file,
    /// line, column and field.
    pub fn from_ron_str(text: &str, file_name: &str) -> Result<Self, CaseError> {
        case_from_ron(text, file_name, Self::validate)
    }

    /// [`FlightCase::from_ron_str`], with the files the case names read relative to
    /// `base_dir` and checked ([`FlightCase::validate_in`]).
    pub fn from_ron_str_in(
        text: &str,
        file_name: &str,
        base_dir: Option<&Path>,
    ) -> Result<Self, CaseError> {
        case_from_ron(text, file_name, |case: &Self| case.validate_in(base_dir))
    }

    /// Reads, parses and validates a case file, its files relative to its folder.
    pub fn from_path(path: &Path) -> Result<Self, CaseError> {
        case_from_path(path, |case: &Self, base_dir| case.validate_in(base_dir))
    }

    /// Serialises the case as RON (pretty), starting `FlightCase(`.
    pub fn to_ron_string(&self) -> Result<String, CaseError> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default().struct_names(true))
            .map_err(|e| CaseError::Io {
                file: String::new(),
                message: e.to_string(),
            })
    }

    /// Rejects what no flight can run (crate documentation), before anything runs.
    pub fn validate(&self) -> Result<(), CaseError> {
        self.validate_own()?;
        let handoff = crate::phases::handoff_stop(self)?;
        let release_m = self.free_fall.initial.altitude_m;
        if let Some(h) = handoff.altitude_m.filter(|h| *h >= release_m) {
            return Err(CaseError::invalid(
                "stages[0].trigger",
                h,
                &format!(
                    "the hand-off altitude must lie below the release (free_fall.initial.\
                     altitude_m = {} m): the free fall ends falling through it",
                    edl_core::limits::format_number(release_m)
                ),
            ));
        }
        crate::phases::tumsim_case(self, &handoff)
            .validate()
            .map_err(|e| crate::phases::free_fall_field(e, self))?;
        crate::phases::parsim_case(self, None)
            .validate()
            .map_err(crate::phases::descent_field)
    }

    /// [`FlightCase::validate`], then the atmosphere's and the wind's files are read
    /// (relative to `base_dir`) and checked.
    pub fn validate_in(&self, base_dir: Option<&Path>) -> Result<(), CaseError> {
        self.validate()?;
        crate::phases::parsim_case(self, None)
            .validate_in(base_dir)
            .map_err(crate::phases::descent_field)
    }

    /// The flight's own rules: a planet TumSim has too, at least one stage, the limits.
    fn validate_own(&self) -> Result<(), CaseError> {
        match self.earth.model {
            EarthModel::Flat => {
                return Err(CaseError::invalid(
                    "earth.model",
                    "Flat",
                    "is not available for a flight: TumSim's flat frame is North-East-Down, \
                     ParSim's East-North-Up (use Spherical, RotatingSphere or Wgs84)",
                ));
            }
            EarthModel::Wgs84 if self.earth.rotation_rad_s != edl_core::constants::WGS84_OMEGA => {
                return Err(CaseError::invalid(
                    "earth.rotation_rad_s",
                    self.earth.rotation_rad_s,
                    "must be WGS-84's 7.292115e-5 rad/s with `Wgs84` (TumSim's WGS-84 turns at \
                     that rate; RotatingSphere takes any rate)",
                ));
            }
            EarthModel::Wgs84 | EarthModel::Spherical | EarthModel::RotatingSphere => {}
            other => {
                return Err(CaseError::invalid(
                    "earth.model",
                    format!("{other:?}"),
                    "is not a planet this version of edl-flight supports",
                ));
            }
        }
        if self.stages.is_empty() {
            return Err(CaseError::invalid(
                "stages",
                "[]",
                "must hold at least one stage: the first one's trigger ends the free fall",
            ));
        }
        let m = self.descent_body.mass_kg;
        DESCENT_MASS
            .check(m)
            .map_err(|reason| CaseError::invalid("descent_body.mass_kg", m, &reason))?;
        let c = &self.deployment_check;
        for (field, limit, bounds) in [
            (
                "deployment_check.max_bay_flow_angle_deg",
                c.max_bay_flow_angle_deg,
                BAY_FLOW_ANGLE,
            ),
            ("deployment_check.max_rate_deg_s", c.max_rate_deg_s, RATE),
        ] {
            if let Some(v) = limit {
                bounds
                    .check(v)
                    .map_err(|reason| CaseError::invalid(field, v, &reason))?;
            }
        }
        Ok(())
    }

    /// The first stage's trigger: the hand-off event.
    pub fn handoff_trigger(&self) -> Option<&Trigger> {
        self.stages.first().map(|s| &s.trigger)
    }
}
