//! Running a flight: the free fall to the hand-off, the state handed over, the canopies.
//!
//! 1. The flight is validated ([`crate::FlightCase::validate`]).
//! 2. TumSim runs the free fall ([`crate::phases`]) until the hand-off: the first stage's
//!    trigger (falling through its altitude, Mach number or dynamic pressure, or reaching its
//!    time) or the attitude condition `free_fall.attitude_handoff` held, whichever comes first
//!    (`handoff.reason`: `trigger_altitude`, `trigger_time`, `trigger_mach`,
//!    `trigger_dynamic_pressure`, `attitude`). A ground impact first is
//!    [`FlightError::LandedBeforeHandoff`]; `integration.max_time_s` first,
//!    [`FlightError::NoHandoff`].
//! 3. The last state of the free fall, its ECI position and velocity as TumSim's integrator
//!    ended (the ECI columns of its last sample, unrounded), starts ParSim
//!    ([`edl_parsim::run_from_state`]) at the hand-off time, in the same frame: no
//!    conversion, bit for bit (tests/continuity.rs).
//! 4. The budget is one: ParSim gets the steps and the wall time the free fall left (at
//!    least one step and 1 ms).

use std::path::Path;
use std::time::Instant;

use edl_atmos::SoundingCache;
use edl_core::finite::first_non_finite;
use edl_parsim::{At, MaxSpeed, Summary};
use edl_tumsim::EventKind;
use edl_tumsim::output::Peak;

use crate::case::FlightCase;
use crate::error::FlightError;
use crate::handoff::{inertial_state, report};
use crate::output::{FlightOutput, FlightSummary};
use crate::phases::{handoff_stop, parsim_case, tumsim_case};

/// Runs a flight; relative file paths (a sounding) against the working directory.
pub fn run(case: &FlightCase) -> Result<FlightOutput, FlightError> {
    run_in(case, None)
}

/// [`run`] with relative file paths resolved against `base_dir` (the case file's folder).
pub fn run_in(case: &FlightCase, base_dir: Option<&Path>) -> Result<FlightOutput, FlightError> {
    run_shared(case, base_dir, &SoundingCache::new())
}

/// [`run_in`] reading sounding files through `soundings`, shared with other runs (a study's).
/// The same output, bit for bit.
pub fn run_shared(
    case: &FlightCase,
    base_dir: Option<&Path>,
    soundings: &SoundingCache,
) -> Result<FlightOutput, FlightError> {
    let started = Instant::now();
    case.validate()?;
    let stop = handoff_stop(case)?;
    let free = edl_tumsim::run_shared(&tumsim_case(case, &stop), base_dir, soundings)
        .map_err(|e| FlightError::FreeFall(Box::new(e)))?;
    let Some(end) = free.events().last() else {
        return Err(FlightError::NoHandoff {
            time_s: 0.0,
            altitude_m: case.free_fall.initial.altitude_m,
        });
    };
    let s = &end.sample;
    let reason = match end.kind {
        EventKind::StopAltitude => "trigger_altitude",
        EventKind::StopMach => "trigger_mach",
        EventKind::StopDynamicPressure => "trigger_dynamic_pressure",
        EventKind::StopAttitude => "attitude",
        EventKind::EndTime
            if stop
                .time_s
                .is_some_and(|t| t <= case.integration.max_time_s) =>
        {
            "trigger_time"
        }
        EventKind::GroundImpact => {
            return Err(FlightError::LandedBeforeHandoff {
                time_s: s.time_s(),
                speed_m_s: s.get("speed_m_s").unwrap_or(f64::NAN),
            });
        }
        _ => {
            return Err(FlightError::NoHandoff {
                time_s: s.time_s(),
                altitude_m: s.altitude_m(),
            });
        }
    };
    let start = inertial_state(s);
    let mut descent = parsim_case(case, Some(start.time_s));
    let steps = free.summary().integrator_stats.steps();
    descent.budget.max_steps = case.budget.max_steps.saturating_sub(steps).max(1);
    descent.budget.max_wall_time_s =
        (case.budget.max_wall_time_s - started.elapsed().as_secs_f64()).max(0.001);
    let canopies = edl_parsim::run_from_state(&descent, &start, base_dir, soundings)
        .map_err(|e| FlightError::Canopies(Box::new(e)))?;
    let handoff = report(s, reason, &start.place(&descent), &case.deployment_check);
    let mut summary = canopies.summary().clone();
    whole_flight_maxima(&mut summary, free.summary());
    // ParSim's summary already holds its case warnings; the flight's own come first.
    let mut warnings: Vec<_> = crate::phases::case_warnings(case)
        .into_iter()
        .filter(|w| !summary.warnings.contains(w))
        .collect();
    warnings.append(&mut summary.warnings);
    // TumSim's `stop_*_not_reached`: the hand-off conditions that did not come first, as
    // `handoff.reason` says.
    warnings.extend(
        free.summary()
            .warnings
            .iter()
            .filter(|w| !(w.code.starts_with("stop_") && w.code.ends_with("_not_reached")))
            .cloned(),
    );
    summary.warnings = warnings;
    let flight = FlightSummary {
        flight_pass: summary.envelope_pass && handoff.deployment.pass,
        descent: summary,
        handoff,
        free_fall: free.summary().clone(),
    };
    if let Some((path, _)) = first_non_finite(&flight) {
        return Err(FlightError::NonFinite {
            field: path,
            time_s: flight.descent.landing.time_s,
        });
    }
    Ok(FlightOutput {
        free_fall: free,
        canopies,
        descent_case: descent,
        summary: flight,
    })
}

/// The speed, Mach and dynamic-pressure maxima of the canopy phases replaced by the free
/// fall's where those are larger.
fn whole_flight_maxima(summary: &mut Summary, free: &edl_tumsim::Summary) {
    let p = &free.max_speed_m_s;
    if p.value > summary.max_speed.speed_m_s {
        summary.max_speed = MaxSpeed {
            speed_m_s: p.value,
            time_s: p.time_s,
            altitude_m: p.altitude_m,
        };
    }
    larger(
        &mut summary.max_mach,
        &mut summary.max_mach_at,
        &free.max_mach,
    );
    larger(
        &mut summary.max_dynamic_pressure_pa,
        &mut summary.max_dynamic_pressure_at,
        &free.max_dynamic_pressure_pa,
    );
}

/// `value` and `at` replaced by the peak `p` if it is larger.
fn larger(value: &mut f64, at: &mut At, p: &Peak) {
    if p.value > *value {
        *value = p.value;
        *at = At {
            time_s: p.time_s,
            altitude_m: p.altitude_m,
        };
    }
}
