//! The phase-by-phase driver of a run: the initial state, one edl-ode integration per phase
//! up to the next event (the recorder, [`crate::recorder`], watching every step; the event
//! functions, [`crate::events`]; the stage state machine, [`crate::stages`], switching the
//! configuration at each event), the landing, and the summary.
//!
//! Bounded work (DESIGN.md §5): the run's step budget (`budget.max_steps`, over all phases and
//! the mass variants) is each phase's `max_steps` less what earlier phases used, its wall-clock
//! budget (`budget.max_wall_time_s`, from the start of the run) edl-ode's deadline, read between
//! steps. No output holds a non-finite number: every accepted step's end values (the maxima's
//! candidates), every event and the summary are checked, and the first non-finite one fails the
//! run naming the quantity, the time and the phase ([`SimError::NonFinite`]).

use std::time::{Duration, Instant};

use edl_core::budget::RunBudget;
use edl_core::finite::first_non_finite;
use edl_ode::{Bdf, Dopri5, Options};

use crate::case::ParSimCase;
use crate::elastic::{ElasticModel, join, split};
use crate::error::SimError;
use crate::geometry::{Geometry, InertialState};
use crate::model::{
    Air, CanopyAero, Model, NO_CANOPY, PhaseConfig, Q_BODY, Q_DECEL, Q_DYNP, Q_HEAT, Q_MACH,
    Q_SPEED, Q_STAGE0, Q_TOTAL, RawRow, State, position,
};
use crate::opening::AreaLaw;
use crate::output::{
    At, EnvelopeResult, Event, InitialSummary, Landing, LimitCheck, MaxSpeed, OpeningPeak,
    PeakForce, RangeCheck, Row, RunStats, StageSummary, Summary,
};
use crate::phase::{PhaseContext, StepLimits, Stop, integrate_phase};
use crate::recorder::{Best, Recorder};
use crate::stages::{PhaseModel, Sim, StageRt};
use crate::warnings::{RunFacts, run_warnings};

/// Factor on `integration.rtol` and `atol` handed to Dopri5: √(4/6). Dopri5's error norm is the
/// root mean square over the state's components; a trajectory in a plane through the centre
/// (every 2-D case) has two components that stay zero, so the norm over six would be √(4/6) of
/// the norm over the four of the plane. Scaling both tolerances by √(4/6) makes the norm of the
/// 3-D state of a planar trajectory the 2-D norm: the paper's tolerances keep their meaning and
/// the 2-D cases take the 2-D steps (a 3-D trajectory gets a slightly tighter control).
const TOLERANCE_SCALE: f64 = 0.816_496_580_927_726;

/// The work budget of one run (nominal mass and mass variants together).
pub(crate) struct Budget {
    max_steps: u64,
    used_steps: u64,
    max_wall_time_s: f64,
    deadline: Instant,
}

impl Budget {
    /// The budget of a run starting now.
    pub(crate) fn start(b: &RunBudget) -> Self {
        let now = Instant::now();
        // A wall time beyond what `Instant` can represent is no limit.
        let deadline = Duration::try_from_secs_f64(b.max_wall_time_s)
            .ok()
            .and_then(|d| now.checked_add(d))
            .unwrap_or(now + Duration::from_secs(86_400 * 365));
        Budget {
            max_steps: b.max_steps,
            used_steps: 0,
            max_wall_time_s: b.max_wall_time_s,
            deadline,
        }
    }

    pub(crate) fn remaining_steps(&self) -> u64 {
        self.max_steps.saturating_sub(self.used_steps)
    }

    pub(crate) fn step_limit(&self) -> String {
        format!("step budget (budget.max_steps = {})", self.max_steps)
    }

    pub(crate) fn wall_limit(&self) -> String {
        format!(
            "wall-clock budget (budget.max_wall_time_s = {} s)",
            edl_core::limits::format_number(self.max_wall_time_s)
        )
    }
}

/// The result of one run (one mass).
pub(crate) struct RunData {
    pub rows: Vec<RawRow>,
    /// The canopy's states of the rows on elastic lines ([`RawRow::canopy`]).
    pub canopy_rows: Vec<[f64; 6]>,
    pub configs: Vec<PhaseConfig>,
    /// The integrations of the phases, when the rows are kept (for [`crate::RhsFloor`]).
    pub spans: Vec<PhaseSpan>,
    pub phases: Vec<String>,
    pub events: Vec<Event>,
    pub summary: Summary,
}

/// One phase's integration as the run made it: its configuration (index into
/// [`RunData::configs`]), start, end (the event or timer that ended it) and step options.
#[derive(Clone, Debug)]
pub(crate) struct PhaseSpan {
    pub config: u32,
    pub t0: f64,
    pub y0: State,
    pub t1: f64,
    pub h_max: f64,
    pub h_initial: Option<f64>,
}

/// Dopri5's options of a phase: the case's tolerances scaled by [`TOLERANCE_SCALE`].
pub(crate) fn phase_options(
    ig: &crate::case::Integration,
    h_max: f64,
    h_initial: Option<f64>,
    t_span: f64,
) -> Options<6> {
    let options =
        Options::<6>::new(TOLERANCE_SCALE * ig.rtol, TOLERANCE_SCALE * ig.atol).with_h_max(h_max);
    match h_initial {
        Some(h) => options.with_h_initial(h.min(h_max).min(t_span).max(1e-9)),
        None => options,
    }
}

/// Bdf's options of a phase on elastic lines ([`crate::elastic`], "Error control"): the case's
/// `rtol` on every component; its `atol` on the body's, and on the canopy's position and
/// velocity relative to the body at least `rtol` of the line length `length_m` and of the body's
/// speed `speed_m_s` at the phase's start. Bdf's own initial step: the rigid phase's last step
/// would be far too long for a snatch.
pub(crate) fn elastic_options(
    ig: &crate::case::Integration,
    h_max: f64,
    length_m: f64,
    speed_m_s: f64,
) -> Options<12> {
    let atol = nalgebra::SVector::<f64, 12>::from_fn(|i, _| match i {
        6..9 => ig.atol.max(ig.rtol * length_m),
        9..12 => ig.atol.max(ig.rtol * speed_m_s),
        _ => ig.atol,
    });
    let tol = edl_ode::Tolerances::per_component(nalgebra::SVector::repeat(ig.rtol), atol);
    Options::<12>::with_tolerances(tol).with_h_max(h_max)
}

/// Runs the (validated) case in the resolved atmosphere `air` with the body mass multiplied by
/// `mass_factor`, from `start` (an inertial state after release) when given, else from the
/// case's release.
pub(crate) fn run_from(
    case: &ParSimCase,
    air: Air,
    mass_factor: f64,
    keep_rows: bool,
    budget: &mut Budget,
    start: Option<&InertialState>,
) -> Result<RunData, SimError> {
    let ig = &case.integration;
    let geo = Geometry::of(case);
    let init = &case.initial;
    let (t_start, y0) = geo.start(case, start);
    let y0 = State::from(y0);
    let n = case.stages.len();
    let canopies = canopies_of(case);
    let theta0 = geo.downrange_angle(t_start, &position(&y0), 0.0);
    let mut sim = Sim {
        case,
        geo,
        air,
        canopies,
        mass: case.body.mass_kg * mass_factor,
        t0: init.time_s,
        t: t_start,
        y: y0,
        cfg: PhaseConfig {
            laws: vec![AreaLaw::Off; n],
            shocks: vec![None; n],
            body_on: true,
            body_alpha: case.body.alpha_deg,
            elastic: None,
        },
        configs: Vec::new(),
        rt: vec![StageRt::default(); n],
        timers: Vec::new(),
        conds: Vec::new(),
        sensors: Default::default(),
        events: Vec::new(),
        phases: Vec::new(),
        theta_ref: theta0,
        armed_now: Vec::new(),
        disreef_altitudes: Vec::new(),
        canopy: None,
    };
    let transitions: Vec<usize> = case.stages.iter().map(|s| 1 + s.reefing.len()).collect();
    let mut rec = Recorder::new(&transitions, keep_rows, t_start, ig.output_step_s, theta0);
    if keep_rows {
        let est = ((ig.max_time_s.min(3600.0)) / ig.output_step_s) as usize;
        rec.rows.reserve(est.min(200_000));
    }
    let initial_state = sim.state_at();
    sim.event("release", None);
    if n > 0 {
        sim.arm(0)?;
    }
    let t_limit = init.time_s + ig.max_time_s;
    let mut stats = RunStats::default();
    let ground = case.ground_altitude_m;
    let landing_state: State;
    let mut h_initial: Option<f64> = None;
    let mut spans = Vec::new();
    loop {
        sim.theta_ref = rec.theta_reference(&sim.geo);
        rec.phase = sim.label();
        rec.set_transitions(sim.rt.iter().map(StageRt::disreefs));
        rec.watch_lines(sim.cfg.elastic.filter(|e| e.stretched).map(|e| e.stage));
        if keep_rows {
            sim.configs.push(sim.cfg.clone());
            rec.config = (sim.configs.len() - 1) as u32;
        }
        let t_end = sim.timers.iter().map(|(at, _)| *at).fold(t_limit, f64::min);
        let transient = sim
            .cfg
            .laws
            .iter()
            .filter_map(|l| l.transient_duration())
            .fold(f64::INFINITY, f64::min);
        let h_max = if transient.is_finite() {
            (ig.max_step_inflation_fraction * transient).min(ig.max_step_free_fall_s)
        } else {
            ig.max_step_free_fall_s
        };
        let remaining = budget.remaining_steps();
        if remaining == 0 {
            return Err(SimError::BudgetExceeded {
                limit: budget.step_limit(),
                phase: sim.phases[rec.phase as usize].clone(),
                time_s: rec.last.0,
                reached: sim.reached_at(rec.last),
            });
        }
        let step_limits = StepLimits {
            max_steps: usize::try_from(remaining).unwrap_or(usize::MAX),
            deadline: budget.deadline,
        };
        let (phase_t0, phase_y0, phase_h_initial) = (sim.t, sim.y, h_initial);
        let conds = sim.conds.clone();
        let disreef_altitudes = sim.disreef_altitudes.clone();
        let ctx = PhaseContext {
            ground,
            conds: &conds,
            disreef_altitudes: &disreef_altitudes,
            t_end,
            limits: &step_limits,
        };
        let end = match sim.phase_model() {
            PhaseModel::Rigid(model) => {
                rec.point(&model, sim.t, &sim.y);
                let options = phase_options(ig, h_max, h_initial, t_end - sim.t);
                let solver = Dopri5::new(ctx.options(options));
                let r = integrate_phase(&sim, &model, solver, sim.y, &ctx, &mut rec);
                r.map(|e| e.map(|y| (y, None)))
            }
            PhaseModel::Elastic(model) => {
                let y0 = join(&sim.y, &sim.canopy.unwrap_or(sim.y));
                rec.point(&model, sim.t, &y0);
                let speed = sim.diag_now().0.speed;
                let options = elastic_options(ig, h_max, model.riser.length_m, speed);
                let solver = Bdf::new(ctx.options(options)).with_max_order(2);
                let r = integrate_phase(&sim, &model, solver, y0, &ctx, &mut rec);
                r.map(|e| {
                    e.map(|y| {
                        let (body, canopy) = split(&y);
                        (body, Some(canopy))
                    })
                })
            }
        };
        let end = end.map_err(|e| e.into_error(case, &sim, &rec, budget))?;
        budget.used_steps += end.stats.steps();
        stats.add(&end.stats, end.elastic);
        stats.phases += 1;
        if end.last_h > 0.0 {
            h_initial = Some(end.last_h);
        }
        let ((y, canopy), stop) = (end.state, end.stop);
        sim.t = end.t;
        sim.y = y;
        sim.canopy = canopy;
        sim.theta_ref = rec.theta_reference(&sim.geo);
        if keep_rows && !end.elastic {
            spans.push(PhaseSpan {
                config: rec.config,
                t0: phase_t0,
                y0: phase_y0,
                t1: sim.t,
                h_max,
                h_initial: phase_h_initial,
            });
        }
        match stop {
            Stop::Event(index) => {
                if index == 0 {
                    landing_state = sim.y;
                    break;
                }
                let line_stretch =
                    crate::events::line_stretch_index(conds.len(), disreef_altitudes.len());
                let disreef =
                    (index.checked_sub(1 + conds.len())).and_then(|i| disreef_altitudes.get(i));
                if index == line_stretch {
                    let k = sim.cfg.elastic.map_or(0, |e| e.stage);
                    sim.line_stretch(k)?;
                } else if let Some(&(k, _)) = disreef {
                    sim.disreef(k)?;
                } else {
                    // the armed stage's condition fired
                    let armed = sim.rt.iter().position(|r| r.trigger.is_none()).unwrap_or(0);
                    sim.fire(armed)?;
                }
            }
            Stop::End => {
                let due = sim.timers.iter().any(|(at, _)| *at <= sim.t + 1e-9);
                if !due {
                    return Err(SimError::NoLanding {
                        max_time_s: ig.max_time_s,
                        reached: sim.reached_at(rec.last),
                    });
                }
                sim.process_timers()?;
            }
        }
        sim.altitudes_met()?;
    }
    // landing row
    sim.y = landing_state;
    let land_label = sim.label_index("landed".to_string());
    rec.phase = land_label;
    match sim.phase_model() {
        PhaseModel::Rigid(model) => rec.point(&model, sim.t, &sim.y),
        PhaseModel::Elastic(model) => {
            let y = join(&sim.y, &sim.canopy.unwrap_or(sim.y));
            rec.point(&model, sim.t, &y);
        }
    }
    sim.theta_ref = rec.theta_reference(&sim.geo);
    sim.event("landing", None);
    let (dl, _) = sim.diag_now();
    let landed_at = sim
        .geo
        .planet
        .geodetic(sim.t - sim.geo.t0, &position(&sim.y));
    let (drift, bearing) = sim.geo.planet.distance_bearing(&sim.geo.site, &landed_at);
    let landing = Landing {
        time_s: sim.t,
        speed_m_s: dl.speed,
        range_m: sim.geo.range(dl.theta),
        vertical_speed_m_s: dl.v_v,
        horizontal_speed_m_s: dl.v_h,
        flight_path_angle_deg: dl.fpa_deg,
        airspeed_m_s: dl.airspeed,
        latitude_deg: dl.place.latitude_deg,
        longitude_deg: dl.place.longitude_deg,
        north_m: dl.place.north,
        east_m: dl.place.east,
        drift_m: drift,
        bearing_deg: bearing.to_degrees(),
    };
    let best = &rec.best;
    let at = |k: usize| At {
        time_s: best[k].t,
        altitude_m: best[k].altitude,
    };
    let mut stages = Vec::with_capacity(n);
    let mut all_pass = true;
    for (k, s) in case.stages.iter().enumerate() {
        let rt = &sim.rt[k];
        let deployed = rt.trigger.is_some();
        let env = &s.envelope;
        let peaks = if s.reefing.is_empty() {
            Vec::new()
        } else {
            opening_peaks(rt, k, &rec, env.max_force_n)
        };
        // a reefed stage's peak is the largest of its transitions' (the first of equal ones)
        let largest = peaks.iter().fold(None::<&OpeningPeak>, |m, p| match m {
            Some(m) if m.force_n >= p.force_n => Some(m),
            _ => Some(p),
        });
        let peak = match (rt.line_stretch.is_some(), largest) {
            (false, _) => None,
            (true, Some(p)) => Some(PeakForce {
                force_n: p.force_n,
                time_s: p.time_s,
                altitude_m: p.altitude_m,
            }),
            (true, None) => {
                let b = best[Q_STAGE0 + k];
                Some(PeakForce {
                    force_n: b.value,
                    time_s: b.t,
                    altitude_m: b.altitude,
                })
            }
        };
        let max_force = env.max_force_n.map(|limit| {
            let value = peak.map_or(0.0, |p| p.force_n);
            LimitCheck {
                value,
                limit,
                margin: 1.0 - value / limit,
                pass: value <= limit && rt.line_stretch.is_some(),
            }
        });
        let range_check = |r: &crate::case::Range, value: f64| {
            let low = if r.min > 0.0 {
                value / r.min - 1.0
            } else {
                f64::INFINITY
            };
            let high = 1.0 - value / r.max;
            RangeCheck {
                value,
                min: r.min,
                max: r.max,
                margin: low.min(high),
                pass: value >= r.min && value <= r.max,
            }
        };
        // A range on a value at line stretch; a stage that never reached it fails.
        let at_line_stretch = |r: &Option<crate::case::Range>, value: Option<f64>| {
            r.as_ref().map(|r| match value {
                Some(v) => range_check(r, v),
                None => RangeCheck {
                    value: 0.0,
                    min: r.min,
                    max: r.max,
                    margin: -1.0,
                    pass: false,
                },
            })
        };
        let ls = rt.line_stretch.as_ref();
        let dynamic_pressure = at_line_stretch(
            &env.dynamic_pressure_pa,
            ls.map(|ls| ls.dynamic_pressure_pa),
        );
        let mach = at_line_stretch(&env.mach, ls.map(|ls| ls.mach));
        let pass = rt.line_stretch.is_some()
            && max_force.is_none_or(|c| c.pass)
            && dynamic_pressure.is_none_or(|c| c.pass)
            && mach.is_none_or(|c| c.pass);
        all_pass &= pass;
        stages.push(StageSummary {
            name: s.name.clone(),
            deployed,
            deploy: rt.trigger,
            trigger_sensor_altitude_m: rt.sensor_reading,
            line_stretch: rt.line_stretch,
            full_open: rt.full_open,
            line_length_m: s.line_length_m,
            inflation_time_s: rt.inflation_time,
            released_time_s: rt.released,
            peak_force: peak,
            peaks,
            snatch_force: rec.snatch[k].map(peak_of),
            inflation_peak_force: rec.inflation_peak[k].map(peak_of),
            lines_rigid_time_s: rt.rigid,
            steady_force_at_full_open_n: rt.steady_at_open,
            envelope: EnvelopeResult {
                pass,
                max_force,
                dynamic_pressure,
                mach,
            },
        });
    }
    let warnings = run_warnings(&RunFacts {
        case,
        geo: &sim.geo,
        air: &sim.air,
        mass_kg: sim.mass,
        landing_speed_m_s: landing.speed_m_s,
        opened: sim.rt.iter().map(|r| r.full_open.is_some()).collect(),
        deployed: sim.rt.iter().map(|r| r.trigger.is_some()).collect(),
        armed_now: &sim.armed_now,
    });
    let summary = Summary {
        case_name: case.name.clone(),
        initial: InitialSummary {
            time_s: initial_state.time_s,
            altitude_m: initial_state.altitude_m,
            range_m: initial_state.range_m,
            speed_m_s: initial_state.speed_m_s,
            flight_path_angle_deg: init.flight_path_angle_deg,
            mass_kg: sim.mass,
        },
        landing,
        max_speed: MaxSpeed {
            speed_m_s: best[Q_SPEED].value,
            time_s: best[Q_SPEED].t,
            altitude_m: best[Q_SPEED].altitude,
        },
        max_mach: best[Q_MACH].value,
        max_mach_at: at(Q_MACH),
        max_dynamic_pressure_pa: best[Q_DYNP].value,
        max_dynamic_pressure_at: at(Q_DYNP),
        max_heat_flux_w_m2: best[Q_HEAT].value,
        max_heat_flux_at: at(Q_HEAT),
        heat_load_j_m2: rec.heat_load,
        max_deceleration_g: best[Q_DECEL].value,
        max_deceleration_at: at(Q_DECEL),
        max_body_drag_n: best[Q_BODY].value,
        max_total_force_n: best[Q_TOTAL].value,
        stages,
        envelope_pass: all_pass,
        stats,
        mass_variants: Vec::new(),
        warnings,
    };
    // Every number of the outputs finite: the events, then the summary (its maxima, margins,
    // stage states).
    let landed = || sim.phases.last().cloned().unwrap_or_default();
    for e in &sim.events {
        if let Some((path, value)) = first_non_finite(e) {
            return Err(SimError::NonFinite {
                quantity: format!("{path} of the `{}` event", e.kind),
                value,
                phase: landed(),
                time_s: e.time_s,
                reached: sim.reached_at(rec.last),
            });
        }
    }
    if let Some((path, value)) = first_non_finite(&summary) {
        return Err(SimError::NonFinite {
            quantity: format!("summary field {path}"),
            value,
            phase: landed(),
            time_s: sim.t,
            reached: sim.reached_at(rec.last),
        });
    }
    Ok(RunData {
        rows: rec.rows,
        canopy_rows: rec.canopy_rows,
        configs: sim.configs,
        spans,
        phases: sim.phases,
        events: sim.events,
        summary,
    })
}

/// A reefed stage's peak load of each transition it started ([`crate::reefing`]): the
/// maximum over the transition in the recorder, or its load at the start when that is larger
/// (a transition another replaced at the same instant has no step of its own), each checked
/// against the envelope's `max_force_N`.
fn opening_peaks(
    rt: &StageRt,
    k: usize,
    rec: &Recorder,
    max_force_n: Option<f64>,
) -> Vec<OpeningPeak> {
    rt.transitions
        .iter()
        .enumerate()
        .map(|(j, start)| {
            let best = rec.stage_peak(k, j);
            let (force_n, time_s, altitude_m) = if best.value >= start.load_n {
                (best.value, best.t, best.altitude)
            } else {
                (start.load_n, start.time_s, start.altitude_m)
            };
            OpeningPeak {
                name: crate::reefing::transition_name(j),
                start_time_s: start.time_s,
                inflation_time_s: start.inflation_time_s,
                force_n,
                time_s,
                altitude_m,
                max_force: max_force_n.map(|limit| LimitCheck {
                    value: force_n,
                    limit,
                    margin: 1.0 - force_n / limit,
                    pass: force_n <= limit,
                }),
            }
        })
        .collect()
}

/// A located maximum as a peak force.
fn peak_of(b: Best) -> PeakForce {
    PeakForce {
        force_n: b.value,
        time_s: b.t,
        altitude_m: b.altitude,
    }
}

/// Derives the trajectory columns of recorded rows (the columns of [`crate::RunOutput`]);
/// `canopy_rows` holds the canopy's states of the rows on elastic lines.
pub(crate) fn materialize(
    case: &ParSimCase,
    air: &Air,
    mass: f64,
    configs: &[PhaseConfig],
    raw: &[RawRow],
    canopy_rows: &[[f64; 6]],
) -> (Vec<Row>, Vec<f64>) {
    let n = case.stages.len();
    let geo = Geometry::of(case);
    let canopies = canopies_of(case);
    let models: Vec<PhaseModel<'_>> = configs
        .iter()
        .map(|c| {
            match c
                .elastic
                .and_then(|e| ElasticModel::new(case, &geo, air, &canopies, mass, c, e))
            {
                Some(m) => PhaseModel::Elastic(m),
                None => PhaseModel::Rigid(Model::new(&case.body, &geo, air, &canopies, mass, c)),
            }
        })
        .collect();
    let mut rows = Vec::with_capacity(raw.len());
    let mut loads = Vec::with_capacity(raw.len() * n);
    let mut buf = vec![0.0; n];
    let mut theta_ref = raw.first().map_or(0.0, |r| {
        geo.downrange_angle(r.t, &position(&State::from(r.y)), 0.0)
    });
    for r in raw {
        let Some(model) = models.get(r.config as usize) else {
            continue;
        };
        let body = State::from(r.y);
        let canopy = (r.canopy != NO_CANOPY)
            .then(|| canopy_rows.get(r.canopy as usize))
            .flatten()
            .map(|c| State::from(*c));
        let (d, lines) = match (model, canopy) {
            (PhaseModel::Elastic(m), Some(c)) => {
                let y = join(&body, &c);
                (m.diag(r.t, &y, theta_ref, &mut buf), m.line_state(&y))
            }
            (PhaseModel::Elastic(m), None) => {
                let d = m.body.diag(r.t, &body, theta_ref, &mut buf);
                (d, crate::elastic::LineState::with_body(&d))
            }
            (PhaseModel::Rigid(m), _) => {
                let d = m.diag(r.t, &body, theta_ref, &mut buf);
                (d, crate::elastic::LineState::with_body(&d))
            }
        };
        theta_ref = d.theta;
        rows.push(Row {
            d,
            range: geo.range(d.theta),
            phase: r.phase,
            lines,
        });
        loads.extend_from_slice(&buf);
    }
    (rows, loads)
}

pub(crate) fn canopies_of(case: &ParSimCase) -> Vec<CanopyAero<'_>> {
    case.stages
        .iter()
        .map(|s| CanopyAero {
            cds0: s.cd0 * s.nominal_area_m2(),
            mach_factor: s.cd_mach_factor.as_ref(),
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    //! Runs past validation: cases `validate` rejects must still end, and end cleanly.
    use super::*;
    use crate::case::Inflation;
    use crate::output::MAX_TRAJECTORY_SAMPLES;

    /// The Stratos III example (`examples/stratos3_alpha0.ron`).
    pub(crate) fn stratos3() -> ParSimCase {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/stratos3_alpha0.ron");
        match ParSimCase::from_path(&p) {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        }
    }

    fn run_unchecked(case: &ParSimCase) -> Result<RunData, SimError> {
        let air = match crate::load_air(case, None, &mut edl_atmos::SoundingFiles::new()) {
            Ok(a) => a,
            Err(e) => panic!("{e}"),
        };
        run_from(case, air, 1.0, true, &mut Budget::start(&case.budget), None)
    }

    /// Issue 11's hang: `earth.radius_m: 1e-300`. The run must end (an error or a result)
    /// within its wall-clock budget, not loop in the maxima search.
    #[test]
    fn a_planet_of_1e_300_m_ends() {
        let mut case = stratos3();
        case.earth.radius_m = 1e-300;
        case.budget.max_wall_time_s = 5.0;
        let t0 = Instant::now();
        let r = run_unchecked(&case);
        assert!(t0.elapsed().as_secs_f64() < 30.0);
        if let Ok(d) = r {
            assert!(first_non_finite(&d.summary).is_none());
        }
    }

    /// Issue 11's `shock_load_factor: 1e308` on the main: the peak load overflows; the run
    /// fails naming the load, in the main's inflation, instead of printing "peak inf kN".
    #[test]
    fn a_shock_factor_of_1e308_fails_naming_the_load() {
        let mut case = stratos3();
        let Inflation::Paper {
            shock_load_factor, ..
        } = &mut case.stages[1].inflation
        else {
            panic!("the example's main uses the paper model")
        };
        *shock_load_factor = 1e308;
        match run_unchecked(&case) {
            Err(SimError::NonFinite {
                quantity,
                phase,
                time_s,
                value,
                reached,
            }) => {
                assert_eq!(quantity, "force_main_N");
                assert_eq!(phase, "main_inflating");
                assert!(value.is_infinite());
                assert!(time_s > 200.0 && time_s < 400.0, "{time_s}");
                assert!(reached.time_s <= time_s && reached.time_s > 200.0);
            }
            Err(e) => panic!("expected NonFinite, got {e}"),
            Ok(_) => panic!("expected NonFinite, got a result"),
        }
    }

    /// Issue 11's `mass_kg: 1e-308`: the state overflows on the first steps; the error says
    /// so (not "atmosphere model failed at altitude inf m").
    #[test]
    fn a_mass_of_1e_308_kg_fails_as_non_finite() {
        let mut case = stratos3();
        case.body.mass_kg = 1e-308;
        match run_unchecked(&case) {
            Err(e @ SimError::NonFinite { .. }) => {
                let msg = e.to_string();
                assert!(msg.starts_with("non-finite "), "{msg}");
                assert!(msg.contains("in phase `free_fall`"), "{msg}");
            }
            Err(e) => panic!("expected NonFinite, got {e}"),
            Ok(_) => panic!("expected NonFinite, got a result"),
        }
    }

    /// The row cap: a run that would record more rows fails when it reaches the limit.
    #[test]
    fn the_trajectory_stops_at_its_row_limit() {
        let mut case = stratos3();
        case.integration.output_step_s = 1e-4;
        match run_unchecked(&case) {
            Err(SimError::OutputTooLarge { limit, time_s, .. }) => {
                assert_eq!(limit, MAX_TRAJECTORY_SAMPLES);
                // One row every 1e-4 s (and a few at events) until the cap.
                let expected = MAX_TRAJECTORY_SAMPLES as f64 * 1e-4;
                assert!((time_s - expected).abs() < 0.01, "{time_s} vs {expected}");
            }
            Err(e) => panic!("expected OutputTooLarge, got {e}"),
            Ok(_) => panic!("expected OutputTooLarge, got a result"),
        }
    }
}
