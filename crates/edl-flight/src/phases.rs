//! The two simulators' cases of a flight, and the field paths of their errors in the flight
//! file.
//!
//! - The 6DOF phase is a [`TumSimCase`] with the flight's planet, atmosphere, wind and ground,
//!   `free_fall`'s body, aerodynamics, initial state, integrator, output step and bay normal,
//!   and a stop at the hand-off ([`HandoffStop`]): falling through the first stage's trigger
//!   altitude (`stop.stop_altitude_m`), or its trigger time (`stop.end_time_s`); otherwise the
//!   end time is `integration.max_time_s`.
//! - The canopy phases are a [`ParSimCase`] with the same planet, atmosphere, wind and ground,
//!   `descent_body` with the flight's one mass (`free_fall.body.mass_kg`), the stages,
//!   `integration` and the launch site; its `initial` is the release point of `free_fall`
//!   (latitude, longitude, altitude, the Earth-relative speed, flight-path angle and heading of
//!   its NED velocity; heading 90° when it has no horizontal part) at t = 0, which places the
//!   launch site (default: the ground point below the release) and the downrange, and is the
//!   release time of `TimeAfterRelease` triggers. The run starts from the handed-over state
//!   ([`edl_parsim::run_from_state`]); the first stage's trigger becomes
//!   `TimeAfterRelease(time_s: <hand-off time>)`, so that it fires at the start of the run, at
//!   the hand-off, exactly.
//! - Planets: `Spherical` is TumSim's `Spherical(radius_m, rotation_rad_s: 0)` with point-mass
//!   gravity `earth.mu_m3_s2`, `RotatingSphere` the same at `earth.rotation_rad_s`, `Wgs84`
//!   TumSim's `Wgs84` with `earth.gravity` (WGS-84's rotation rate only). Both simulators put
//!   ECI = ECEF at t = 0 with the Earth turning about +z at ω; ParSim's release time
//!   (`initial.time_s`) is 0, TumSim's start: one frame, one time origin.
//!
//! Hand-off triggers the free fall stops on (TumSim's `stop` fields): `AltitudeBelow`
//! (`stop_altitude_m`), `TimeAfterRelease` and `TimeAfterPrevious` (after the release, for the
//! first stage; `end_time_s`), `MachBelow` (`stop_mach_below`), `DynamicPressureBelow`
//! (`stop_dynamic_pressure_below_Pa`) and `FirstOf` of them (the highest altitude, Mach number
//! and dynamic pressure, the earliest time, and the first of those). Mach and dynamic pressure
//! fire on a downward crossing after the release, as ParSim's do after arming ("after the
//! peak"). `free_fall.attitude_handoff` is TumSim's `stop_attitude` beside them.

use edl_core::case_error::CaseError;
use edl_core::gravity::GravityModel;
use edl_parsim::{EarthModel, Initial, ParSimCase, Trigger};
use edl_tumsim::TumSimCase;
use edl_tumsim::case::{EarthModel as TumEarth, Output, Stop};

use crate::case::FlightCase;

/// Where the free fall ends: falling through an altitude, a Mach number or a dynamic
/// pressure, at a time, or the first of them (the attitude condition is
/// `free_fall.attitude_handoff`, beside these).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HandoffStop {
    /// Hand-off altitude \[m\] (falling through it).
    pub altitude_m: Option<f64>,
    /// Hand-off time after release \[s\].
    pub time_s: Option<f64>,
    /// Hand-off Mach number (falling through it).
    pub mach: Option<f64>,
    /// Hand-off dynamic pressure \[Pa\] (falling through it).
    pub dynamic_pressure_pa: Option<f64>,
}

/// The hand-off of a flight: its first stage's trigger as a stop of the free fall.
pub(crate) fn handoff_stop(case: &FlightCase) -> Result<HandoffStop, CaseError> {
    let mut stop = HandoffStop::default();
    if let Some(t) = case.handoff_trigger() {
        add_trigger(&mut stop, t)?;
    }
    Ok(stop)
}

fn add_trigger(stop: &mut HandoffStop, trigger: &Trigger) -> Result<(), CaseError> {
    match trigger {
        Trigger::AltitudeBelow { altitude_m } => {
            stop.altitude_m = Some(stop.altitude_m.map_or(*altitude_m, |h| h.max(*altitude_m)));
        }
        Trigger::TimeAfterRelease { time_s } | Trigger::TimeAfterPrevious { time_s } => {
            stop.time_s = Some(stop.time_s.map_or(*time_s, |t| t.min(*time_s)));
        }
        // Falling through the larger of two values comes first.
        Trigger::MachBelow { mach } => {
            stop.mach = Some(stop.mach.map_or(*mach, |m| m.max(*mach)));
        }
        Trigger::DynamicPressureBelow {
            dynamic_pressure_pa,
        } => {
            let q = *dynamic_pressure_pa;
            stop.dynamic_pressure_pa = Some(stop.dynamic_pressure_pa.map_or(q, |p| p.max(q)));
        }
        Trigger::FirstOf { triggers } => {
            for t in triggers {
                add_trigger(stop, t)?;
            }
        }
        // Any trigger this version of edl-flight does not know.
        _ => {
            return Err(CaseError::invalid(
                "stages[0].trigger",
                format!("{trigger:?}"),
                "cannot end the free fall: the hand-off trigger must be an altitude, a time, a \
                 Mach number or a dynamic pressure (or FirstOf them)",
            ));
        }
    }
    Ok(())
}

/// The TumSim case of the free fall, stopping at `handoff`.
pub(crate) fn tumsim_case(case: &FlightCase, handoff: &HandoffStop) -> TumSimCase {
    let e = &case.earth;
    let (earth, gravity) = match e.model {
        EarthModel::Wgs84 => (TumEarth::Wgs84, e.gravity),
        EarthModel::RotatingSphere => (
            TumEarth::Spherical {
                radius_m: e.radius_m,
                rotation_rad_s: e.rotation_rad_s,
            },
            GravityModel::PointMass {
                mu_m3_s2: e.mu_m3_s2,
            },
        ),
        // The non-rotating sphere; Flat and any model edl-flight does not know are rejected
        // by validation before this is called.
        _ => (
            TumEarth::Spherical {
                radius_m: e.radius_m,
                rotation_rad_s: 0.0,
            },
            GravityModel::PointMass {
                mu_m3_s2: e.mu_m3_s2,
            },
        ),
    };
    let f = &case.free_fall;
    let max_time = case.integration.max_time_s;
    TumSimCase {
        name: case.name.clone(),
        description: case.description.clone(),
        earth,
        gravity,
        atmosphere: case.atmosphere.clone(),
        wind: case.wind.clone(),
        wind_perturbation: case.wind_perturbation,
        body: f.body.clone(),
        aero: f.aero.clone(),
        initial: f.initial.clone(),
        stop: Stop {
            end_time_s: handoff.time_s.map_or(max_time, |t| t.min(max_time)),
            ground_altitude_m: case.ground_altitude_m,
            stop_altitude_m: handoff.altitude_m,
            stop_mach_below: handoff.mach,
            stop_dynamic_pressure_below_pa: handoff.dynamic_pressure_pa,
            stop_attitude: f.attitude_handoff,
        },
        integrator: f.integrator,
        output: Output {
            output_step_s: f.output_step_s,
            oscillation_windows: Vec::new(),
            report_altitudes_m: Vec::new(),
        },
        budget: case.budget,
        bay_normal_body: f.bay_normal_body,
    }
}

/// The ParSim case of the canopy phases; with `handoff_time_s`, the first stage fires then
/// (the case run from the hand-off), without it the stages are as in the file (validation).
pub(crate) fn parsim_case(case: &FlightCase, handoff_time_s: Option<f64>) -> ParSimCase {
    let i = &case.free_fall.initial;
    let (vn, ve, vd) = (
        i.velocity_north_m_s,
        i.velocity_east_m_s,
        i.velocity_down_m_s,
    );
    let horizontal = vn.hypot(ve);
    let speed = horizontal.hypot(vd);
    let heading_deg = if horizontal > 0.0 {
        ve.atan2(vn).to_degrees().rem_euclid(360.0) % 360.0
    } else {
        90.0
    };
    let mut body = case.descent_body.clone();
    body.mass_kg = case.free_fall.body.mass_kg;
    let mut stages = case.stages.clone();
    if let (Some(t), Some(first)) = (handoff_time_s, stages.first_mut()) {
        first.trigger = Trigger::TimeAfterRelease { time_s: t };
    }
    ParSimCase {
        name: case.name.clone(),
        description: case.description.clone(),
        earth: case.earth.clone(),
        atmosphere: case.atmosphere.clone(),
        wind: case.wind.clone(),
        wind_perturbation: case.wind_perturbation,
        initial: Initial {
            altitude_m: i.altitude_m,
            range_m: 0.0,
            speed_m_s: speed,
            flight_path_angle_deg: if speed > 0.0 {
                (-vd).atan2(horizontal).to_degrees()
            } else {
                0.0
            },
            time_s: 0.0,
            latitude_deg: i.latitude_deg,
            longitude_deg: i.longitude_deg,
            heading_deg,
        },
        launch_site: case.launch_site.clone(),
        body,
        stages,
        ballistic: false,
        ground_altitude_m: case.ground_altitude_m,
        mass_margin: None,
        integration: case.integration.clone(),
        budget: case.budget,
    }
}

/// A TumSim case error with its field path in the flight file.
pub(crate) fn free_fall_field(e: CaseError, case: &FlightCase) -> CaseError {
    let by_time = handoff_stop(case).is_ok_and(|h| h.time_s.is_some());
    let sphere = case.earth.model != EarthModel::Wgs84;
    renamed(e, |field| {
        let own = ["body.", "aero", "initial.", "integrator", "bay_normal_body"];
        if own.iter().any(|p| field.starts_with(p)) {
            format!("free_fall.{field}")
        } else if field == "output.output_step_s" {
            "free_fall.output_step_s".to_string()
        } else if field == "stop.ground_altitude_m" {
            "ground_altitude_m".to_string()
        } else if let Some(rest) = field.strip_prefix("stop.stop_attitude") {
            format!("free_fall.attitude_handoff{rest}")
        } else if field == "stop.stop_altitude_m"
            || field == "stop.stop_mach_below"
            || field == "stop.stop_dynamic_pressure_below_Pa"
            || (field == "stop.end_time_s" && by_time)
        {
            "stages[0].trigger".to_string()
        } else if field == "stop.end_time_s" {
            "integration.max_time_s".to_string()
        } else if sphere && field == "gravity.mu_m3_s2" {
            "earth.mu_m3_s2".to_string()
        } else if let Some(rest) = field.strip_prefix("gravity") {
            format!("earth.gravity{rest}")
        } else {
            field.to_string()
        }
    })
}

/// A ParSim case error with its field path in the flight file.
pub(crate) fn descent_field(e: CaseError) -> CaseError {
    renamed(e, |field| {
        if field == "body.mass_kg" {
            "free_fall.body.mass_kg".to_string()
        } else if let Some(rest) = field.strip_prefix("body") {
            format!("descent_body{rest}")
        } else if let Some(rest) = field.strip_prefix("initial.") {
            match rest {
                "latitude_deg" | "longitude_deg" | "altitude_m" => {
                    format!("free_fall.initial.{rest}")
                }
                _ => "free_fall.initial".to_string(),
            }
        } else {
            field.to_string()
        }
    })
}

/// `e` with its field path mapped by `rename` (errors without a field unchanged).
fn renamed(e: CaseError, rename: impl Fn(&str) -> String) -> CaseError {
    match e {
        CaseError::Invalid {
            location,
            field,
            value,
            reason,
        } => CaseError::Invalid {
            location,
            field: rename(&field),
            value,
            reason,
        },
        CaseError::Parse {
            location,
            field,
            message,
        } => CaseError::Parse {
            location,
            field: rename(&field),
            message,
        },
        other => other,
    }
}

/// The warnings of a (valid) flight before it runs: ParSim's of the canopy phases
/// ([`edl_parsim::case_warnings`], fields named in the flight file), and
/// `descent_mass_replaced` when `descent_body.mass_kg` differs from `free_fall.body.mass_kg`
/// (the one mass of the flight).
pub fn case_warnings(case: &FlightCase) -> Vec<edl_core::warning::Warning> {
    let mut out = edl_parsim::case_warnings(&parsim_case(case, None));
    let (descent, free) = (case.descent_body.mass_kg, case.free_fall.body.mass_kg);
    if descent != free {
        out.push(edl_core::warning::Warning::new(
            "descent_mass_replaced",
            "descent_body.mass_kg",
            format!(
                "{} kg is replaced by free_fall.body.mass_kg = {} kg: one body, one mass",
                edl_core::limits::format_number(descent),
                edl_core::limits::format_number(free)
            ),
        ));
    }
    out
}
