//! Running a case: validation, model construction, integration with events, sampling.
//!
//! Events ([`crate::events`]): ground impact, the stop altitude, Mach number, dynamic
//! pressure and attitude condition that are given (each ends the run), the report altitudes
//! (recorded). The end time ends the integration otherwise. Samples are taken at t = i · `output_step_s`
//! (computed from i, never accumulated) on the integrator's dense output, plus the final state.
//!
//! Bounded work and finite outputs (DESIGN.md §5): the integrator's `max_steps` is
//! `budget.max_steps`, its deadline `budget.max_wall_time_s` from the start of the run (read
//! between steps); the number of samples, at most `end_time_s / output_step_s + 2`, is checked
//! against [`MAX_TRAJECTORY_SAMPLES`] before anything is allocated. Every sample, event and
//! summary number is checked finite: the first that is not fails the run naming the column or
//! field and the time ([`SimError::NonFinite`]). Warnings: `stop_altitude_not_reached`,
//! `stop_mach_not_reached`, `stop_dynamic_pressure_not_reached`, `stop_attitude_not_reached` (a
//! stop condition given that did not end the run) and `report_altitude_not_crossed`.

use std::path::Path;
use std::time::{Duration, Instant};

use edl_core::finite::first_non_finite;
use edl_core::limits::format_number;
use edl_core::warning::Warning;

use edl_ode::{Dop853, Dopri5, OdeError, Options, Rk4, Solution, Solver};

use crate::case::{Integrator, TumSimCase};
use crate::error::SimError;
use crate::events::{Events, Watch};
use crate::model::{Model, N};
use crate::output::{COLUMNS, Event, EventKind, RunOutput, Sample, summarize};

/// Most trajectory samples of one run (1 000 000, about 270 MB): a case whose
/// `stop.end_time_s / output.output_step_s + 2` exceeds it is refused before anything is
/// allocated ([`SimError::OutputTooLarge`]); at most 100 000 are reserved up front.
pub const MAX_TRAJECTORY_SAMPLES: usize = 1_000_000;

/// The phase name of TumSim's single phase, for messages.
const PHASE: &str = "free_fall";

/// Names of the state components, for messages.
const STATE_NAMES: [&str; N] = [
    "r_x_m", "r_y_m", "r_z_m", "v_x_m_s", "v_y_m_s", "v_z_m_s", "q_w", "q_x", "q_y", "q_z",
    "p_rad_s", "q_rad_s", "r_rad_s",
];

/// Options of the adaptive integrators: the tolerances, the step limit if any, the budget.
fn adaptive_options(
    rtol: f64,
    atol: f64,
    max_step_s: Option<f64>,
    max_steps: usize,
    deadline: Instant,
) -> Options<N> {
    let o = Options::new(rtol, atol)
        .with_max_steps(max_steps)
        .with_deadline(deadline);
    match max_step_s {
        Some(h) => o.with_h_max(h),
        None => o,
    }
}

/// Runs a case (validated first) and returns its trajectory, events and summary.
/// A `Table` atmosphere's path is taken relative to the working directory; see [`run_in`].
///
/// ```
/// use edl_tumsim::{TumSimCase, run};
///
/// // A drop from rest at 1 km over a flat Earth without air, stopped on the way down at
/// // 500 m: the stop is found at that altitude, after √(2·500 m / g).
/// let case = TumSimCase::from_ron_str(
///     r#"TumSimCase(
///         earth: Flat(gravity_m_s2: 9.80665),
///         body: (mass_kg: 2.0, inertia_kg_m2: (ixx: 0.01, iyy: 0.05, izz: 0.05)),
///         aero: None,
///         initial: (latitude_deg: 0.0, longitude_deg: 0.0, altitude_m: 1000.0),
///         stop: (end_time_s: 60.0, stop_altitude_m: 500.0),
///     )"#,
///     "stop.ron",
/// )?;
/// let summary = run(&case)?.summary().clone();
/// assert_eq!(summary.end_reason, "stop_altitude");
/// assert!((summary.end.altitude_m - 500.0).abs() < 1e-6);
/// assert!((summary.end.time_s - (2.0 * 500.0 / 9.80665_f64).sqrt()).abs() < 1e-6); // 10.098 s
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(case: &TumSimCase) -> Result<RunOutput, SimError> {
    run_in(case, None)
}

/// [`run`] with relative file paths in the case (a sounding file) resolved against
/// `base_dir` (the case file's folder).
pub fn run_in(case: &TumSimCase, base_dir: Option<&Path>) -> Result<RunOutput, SimError> {
    run_shared(case, base_dir, &edl_atmos::SoundingCache::new())
}

/// [`run_in`] reading its sounding files through `soundings`, shared with other runs (a
/// study's: each file is parsed once for all of them). The same output, bit for bit.
pub fn run_shared(
    case: &TumSimCase,
    base_dir: Option<&Path>,
    soundings: &edl_atmos::SoundingCache,
) -> Result<RunOutput, SimError> {
    case.validate()?;
    run_validated(case, base_dir, &mut soundings.files())
}

/// [`run_in`] after validation (the unit tests run cases validation would reject through it).
fn run_validated(
    case: &TumSimCase,
    base_dir: Option<&Path>,
    soundings: &mut edl_atmos::SoundingFiles,
) -> Result<RunOutput, SimError> {
    let started = Instant::now();
    let t_end = case.stop.end_time_s;
    let dt = case.output.output_step_s;
    // Grid samples t = i·dt ≤ t_end, the initial and the final state: refuse before allocating.
    let requested = (t_end / dt).floor() + 2.0;
    if requested.is_nan() || requested > MAX_TRAJECTORY_SAMPLES as f64 {
        return Err(SimError::OutputTooLarge {
            requested,
            limit: MAX_TRAJECTORY_SAMPLES,
        });
    }
    let model = Model::new(case, base_dir, soundings)?;
    let y0 = model.initial_state(case);
    let events = Events::new(&model, case, &y0);
    let budget = &case.budget;
    let max_steps = usize::try_from(budget.max_steps).unwrap_or(usize::MAX);
    // A wall time beyond what `Instant` can represent is no limit.
    let deadline = Duration::try_from_secs_f64(budget.max_wall_time_s)
        .ok()
        .and_then(|d| started.checked_add(d))
        .unwrap_or(started + Duration::from_secs(86_400 * 365));

    let mut samples: Vec<Sample> = Vec::with_capacity((requested as usize).min(100_000));
    samples.push(model.sample(0.0, &y0));
    let mut next_index: u64 = 1;
    let observer = |step: &edl_ode::DenseStep<'_, N>| {
        let b = step.t_end();
        while samples.len() < MAX_TRAJECTORY_SAMPLES {
            let t = next_index as f64 * dt;
            if t > b || t > t_end {
                break;
            }
            let y = if t == b {
                *step.y_end()
            } else {
                step.interpolate(t)
            };
            samples.push(model.sample(t, &y));
            next_index += 1;
        }
    };

    let result: Result<Solution<N>, OdeError> = match case.integrator {
        Integrator::Dop853 {
            rtol,
            atol,
            max_step_s,
        } => Dop853::new(adaptive_options(
            rtol, atol, max_step_s, max_steps, deadline,
        ))
        .integrate(&model, 0.0, y0, t_end, &events, observer),
        Integrator::Dopri5 {
            rtol,
            atol,
            max_step_s,
        } => Dopri5::new(adaptive_options(
            rtol, atol, max_step_s, max_steps, deadline,
        ))
        .integrate(&model, 0.0, y0, t_end, &events, observer),
        Integrator::Rk4 { step_s } => Rk4::new(step_s)
            .with_max_steps(max_steps)
            .with_deadline(deadline)
            .integrate(&model, 0.0, y0, t_end, &events, observer),
    };
    // The first non-finite sample comes first: it precedes whatever failed after it.
    if let Some(e) = first_non_finite_sample(&samples) {
        return Err(e);
    }
    let last_altitude = samples.last().map_or(f64::NAN, |s| s.altitude_m());
    let solution = result.map_err(|e| match e {
        OdeError::NonFinite { t, component, .. } => SimError::NonFinite {
            quantity: format!(
                "state or derivative {}",
                STATE_NAMES.get(component).copied().unwrap_or("component")
            ),
            phase: PHASE.to_string(),
            time_s: t,
            altitude_m: last_altitude,
        },
        OdeError::TooManySteps { t, .. } => SimError::BudgetExceeded {
            limit: format!("step budget (budget.max_steps = {})", budget.max_steps),
            phase: PHASE.to_string(),
            time_s: t,
            altitude_m: last_altitude,
        },
        OdeError::DeadlineExceeded { t, .. } => SimError::BudgetExceeded {
            limit: format!(
                "wall-clock budget (budget.max_wall_time_s = {} s)",
                format_number(budget.max_wall_time_s)
            ),
            phase: PHASE.to_string(),
            time_s: t,
            altitude_m: last_altitude,
        },
        OdeError::StepSizeUnderflow { t, .. } => SimError::Integration {
            source: e,
            time_s: t,
            altitude_m: last_altitude,
        },
        // Invalid options, and any reason a later edl-ode adds: no time reached to report.
        _ => SimError::Integration {
            source: e,
            time_s: f64::NAN,
            altitude_m: f64::NAN,
        },
    })?;
    if let Some((t, h)) = model.atmosphere_failure.get() {
        if !h.is_finite() {
            return Err(SimError::NonFinite {
                quantity: "altitude".to_string(),
                phase: PHASE.to_string(),
                time_s: t,
                altitude_m: last_altitude,
            });
        }
        return Err(SimError::Atmosphere {
            altitude_m: h,
            time_s: t,
            message: format!(
                "the atmosphere model ({:?}) has no state there",
                case.atmosphere
            ),
        });
    }
    if let Some(i) = solution.y.iter().position(|v| !v.is_finite()) {
        return Err(SimError::NonFinite {
            quantity: format!("state {}", STATE_NAMES[i]),
            phase: PHASE.to_string(),
            time_s: solution.t,
            altitude_m: last_altitude,
        });
    }

    let final_sample = model.sample(solution.t, &solution.y);
    // The final state, unless a grid sample already sits at that time (to 1 ns).
    if samples
        .last()
        .is_none_or(|s| s.time_s() < solution.t - 1e-9)
    {
        samples.push(final_sample);
    }

    let mut ev: Vec<Event> = Vec::with_capacity(solution.recorded.len() + 2);
    ev.push(Event {
        kind: EventKind::Start,
        sample: samples[0],
    });
    for hit in &solution.recorded {
        if let Watch::ReportAltitude(k) = events.watch(hit.index) {
            ev.push(Event {
                kind: EventKind::AltitudeCrossing {
                    altitude_m: case.output.report_altitudes_m[k],
                },
                sample: model.sample(hit.t, &hit.y),
            });
        }
    }
    let end_kind = match events.ended_by(&solution.stop) {
        Some(Watch::Ground) => EventKind::GroundImpact,
        Some(Watch::StopAltitude) => EventKind::StopAltitude,
        Some(Watch::StopMach) => EventKind::StopMach,
        Some(Watch::StopDynamicPressure) => EventKind::StopDynamicPressure,
        Some(Watch::StopAttitude) => EventKind::StopAttitude,
        // Report altitudes are recorded, never stop; the end time.
        Some(Watch::ReportAltitude(_)) | None => EventKind::EndTime,
    };
    ev.push(Event {
        kind: end_kind,
        sample: final_sample,
    });
    let ev_samples: Vec<Sample> = ev.iter().map(|e| e.sample).collect();
    if let Some(e) = first_non_finite_sample(&ev_samples) {
        return Err(e);
    }
    let mut summary = summarize(
        &case.name,
        &samples,
        &ev,
        &case.output.oscillation_windows,
        solution.stats,
    );
    summary.warnings = run_warnings(case, &solution, &events);
    if let Some((path, _)) = first_non_finite(&summary) {
        return Err(SimError::NonFinite {
            quantity: format!("summary field {path}"),
            phase: PHASE.to_string(),
            time_s: solution.t,
            altitude_m: final_sample.altitude_m(),
        });
    }
    Ok(RunOutput {
        samples,
        events: ev,
        summary,
    })
}

/// The error for the first sample holding a non-finite column or quaternion component.
fn first_non_finite_sample(samples: &[Sample]) -> Option<SimError> {
    let mut last_altitude = f64::NAN;
    for s in samples {
        let column = s
            .values
            .iter()
            .position(|v| !v.is_finite())
            .map(|i| COLUMNS[i].to_string())
            .or_else(|| {
                s.q_eci_body
                    .iter()
                    .chain(&s.q_ned_body)
                    .position(|v| !v.is_finite())
                    .map(|i| format!("attitude quaternion component {i}"))
            });
        if let Some(quantity) = column {
            return Some(SimError::NonFinite {
                quantity,
                phase: PHASE.to_string(),
                time_s: s.time_s(),
                altitude_m: last_altitude,
            });
        }
        last_altitude = s.altitude_m();
    }
    None
}

/// Warnings of a finished run: a stop condition given that did not end the run, report
/// altitudes never crossed.
fn run_warnings(case: &TumSimCase, solution: &Solution<N>, events: &Events<'_>) -> Vec<Warning> {
    let end = events.ended_by(&solution.stop);
    let mut out = Vec::new();
    let s = &case.stop;
    for (watch, given, code, field) in [
        (
            Watch::StopAltitude,
            s.stop_altitude_m.map(|h| {
                format!(
                    "falling through the stop altitude of {} m",
                    format_number(h)
                )
            }),
            "stop_altitude_not_reached",
            "stop.stop_altitude_m",
        ),
        (
            Watch::StopMach,
            s.stop_mach_below
                .map(|m| format!("falling through Mach {}", format_number(m))),
            "stop_mach_not_reached",
            "stop.stop_mach_below",
        ),
        (
            Watch::StopDynamicPressure,
            s.stop_dynamic_pressure_below_pa.map(|q| {
                format!(
                    "the dynamic pressure falling through {} Pa",
                    format_number(q)
                )
            }),
            "stop_dynamic_pressure_not_reached",
            "stop.stop_dynamic_pressure_below_Pa",
        ),
        (
            Watch::StopAttitude,
            s.stop_attitude.map(|a| {
                format!(
                    "the bay–flow angle staying at or below {} deg for {} s",
                    format_number(a.max_bay_flow_angle_deg),
                    format_number(a.hold_s)
                )
            }),
            "stop_attitude_not_reached",
            "stop.stop_attitude",
        ),
    ] {
        if let (Some(condition), false) = (given, end == Some(watch)) {
            out.push(Warning::new(
                code,
                field,
                format!(
                    "the run ended at t = {} s without {condition}",
                    format_number(solution.t)
                ),
            ));
        }
    }
    for (i, h) in case.output.report_altitudes_m.iter().enumerate() {
        if !solution
            .recorded
            .iter()
            .any(|hit| events.watch(hit.index) == Watch::ReportAltitude(i))
        {
            out.push(Warning::new(
                "report_altitude_not_crossed",
                format!("output.report_altitudes_m[{i}]"),
                format!(
                    "the run ended at t = {} s without falling through {} m: no state is reported there",
                    format_number(solution.t),
                    format_number(*h)
                ),
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    //! Runs past validation: cases `validate` rejects must still end cleanly.
    use super::*;

    fn stratos3() -> TumSimCase {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/stratos3_tumsim.ron");
        match TumSimCase::from_path(&p) {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        }
    }

    /// Issue 11: a mass of 1e-308 kg overflows the state; the error names a non-finite
    /// quantity in the free fall, not the atmosphere at an infinite altitude.
    #[test]
    fn a_mass_of_1e_308_kg_fails_as_non_finite() {
        let mut case = stratos3();
        case.body.mass_kg = 1e-308;
        match run_validated(&case, None, &mut edl_atmos::SoundingFiles::new()) {
            Err(e @ SimError::NonFinite { .. }) => {
                let msg = e.to_string();
                assert!(msg.starts_with("non-finite "), "{msg}");
                assert!(msg.contains("in phase `free_fall`"), "{msg}");
            }
            Err(e) => panic!("expected NonFinite, got {e}"),
            Ok(_) => panic!("expected NonFinite, got a result"),
        }
    }

    /// The sample limit is checked before anything is allocated.
    #[test]
    fn too_many_samples_are_refused_before_the_run() {
        let mut case = stratos3();
        case.output.output_step_s = 1e-300;
        let t0 = Instant::now();
        match run_validated(&case, None, &mut edl_atmos::SoundingFiles::new()) {
            Err(SimError::OutputTooLarge { requested, limit }) => {
                assert_eq!(limit, MAX_TRAJECTORY_SAMPLES);
                assert!(requested > 1e300);
            }
            Err(e) => panic!("expected OutputTooLarge, got {e}"),
            Ok(_) => panic!("expected OutputTooLarge, got a result"),
        }
        assert!(t0.elapsed().as_secs_f64() < 1.0);
    }
}
