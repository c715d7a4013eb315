//! One phase's integration, from its start to the next event or timer: the rigid point mass by
//! Dopri5, a stage on elastic lines by Bdf ([`crate::elastic`]), both watched by the recorder
//! and the same event functions; and the failures a phase can end with, turned into the run's
//! [`SimError`] with the phase, the time and the last good state.

use std::time::Instant;

use edl_ode::{OdeError, Options, Solver, Stats, StopReason, StoredStep};
use nalgebra::SVector;

use crate::case::ParSimCase;
use crate::error::SimError;
use crate::events::{Cond, Events};
use crate::model::{Q_BODY, Q_DECEL, Q_DYNP, Q_HEAT, Q_MACH, Q_SPEED, Q_STAGE0, Q_TOTAL};
use crate::output::{MAX_TRAJECTORY_SAMPLES, RunStats};
use crate::phase_system::PhaseSystem;
use crate::recorder::Recorder;
use crate::sim::Budget;
use crate::stages::Sim;

/// Names of the state components, for messages: the body's, then the canopy's relative to it.
const STATE_NAMES: [&str; 12] = [
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "canopy_dx_m",
    "canopy_dy_m",
    "canopy_dz_m",
    "canopy_dvx_m_s",
    "canopy_dvy_m_s",
    "canopy_dvz_m_s",
];

/// The name of maxima quantity `k` (its trajectory column).
pub(crate) fn quantity_name(case: &ParSimCase, k: usize) -> String {
    match k {
        Q_SPEED => "speed_m_s".to_string(),
        Q_MACH => "mach".to_string(),
        Q_DYNP => "dynamic_pressure_Pa".to_string(),
        Q_HEAT => "heat_flux_W_m2".to_string(),
        Q_DECEL => "deceleration_g".to_string(),
        Q_BODY => "body_drag_N".to_string(),
        Q_TOTAL => "total_force_N".to_string(),
        _ => case.stages.get(k - Q_STAGE0).map_or_else(
            || format!("quantity {k}"),
            |s| format!("force_{}_N", s.name),
        ),
    }
}

/// The run's budget left for a phase.
pub(crate) struct StepLimits {
    pub max_steps: usize,
    pub deadline: Instant,
}

/// What a phase's integration needs besides the system.
pub(crate) struct PhaseContext<'c> {
    pub ground: f64,
    pub conds: &'c [Cond],
    pub disreef_altitudes: &'c [(usize, f64)],
    pub t_end: f64,
    pub limits: &'c StepLimits,
}

impl PhaseContext<'_> {
    /// The options with the run's remaining step budget and its deadline.
    pub(crate) fn options<const N: usize>(&self, options: Options<N>) -> Options<N> {
        options
            .with_max_steps(self.limits.max_steps)
            .with_deadline(self.limits.deadline)
    }
}

/// Why a phase ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stop {
    /// Event `index` of [`Events`] fired.
    Event(usize),
    /// The phase's end time (a timer, or `max_time_s`).
    End,
}

/// The end of a phase: the time, the state reached (the event's), why, and the work done.
pub(crate) struct PhaseEnd<S> {
    pub t: f64,
    pub state: S,
    pub stop: Stop,
    pub stats: Stats,
    /// The last accepted step's size.
    pub last_h: f64,
    /// Integrated on elastic lines.
    pub elastic: bool,
}

impl<S> PhaseEnd<S> {
    /// The same end with the state mapped.
    pub(crate) fn map<T>(self, f: impl FnOnce(S) -> T) -> PhaseEnd<T> {
        PhaseEnd {
            t: self.t,
            state: f(self.state),
            stop: self.stop,
            stats: self.stats,
            last_h: self.last_h,
            elastic: self.elastic,
        }
    }
}

/// A phase that failed.
pub(crate) enum PhaseFailure {
    /// A recorded quantity was not finite: (time, quantity index, value).
    Quantity(f64, usize, f64),
    /// edl-ode met a non-finite state or derivative component.
    State(f64, usize),
    /// The atmosphere failed at an altitude.
    Atmosphere(f64, edl_atmos::AtmosError),
    /// The trajectory reached its row limit at a time.
    Overflow(f64),
    /// Any other integration failure.
    Ode(OdeError),
}

impl PhaseFailure {
    /// The run's error, in the phase being integrated.
    pub(crate) fn into_error(
        self,
        case: &ParSimCase,
        sim: &Sim<'_>,
        rec: &Recorder,
        budget: &Budget,
    ) -> SimError {
        let phase = sim.phases[rec.phase as usize].clone();
        let reached = sim.reached_at(rec.last);
        match self {
            PhaseFailure::Quantity(t, k, value) => SimError::NonFinite {
                quantity: quantity_name(case, k),
                value,
                phase,
                time_s: t,
                reached,
            },
            PhaseFailure::State(t, component) => SimError::NonFinite {
                quantity: format!(
                    "state or derivative {}",
                    STATE_NAMES.get(component).copied().unwrap_or("component")
                ),
                value: f64::NAN,
                phase,
                time_s: t,
                reached,
            },
            PhaseFailure::Atmosphere(h, source) => {
                if h.is_finite() {
                    SimError::Atmosphere {
                        altitude_m: h,
                        source,
                        reached,
                    }
                } else {
                    SimError::NonFinite {
                        quantity: "altitude".to_string(),
                        value: h,
                        phase,
                        time_s: rec.last.0,
                        reached,
                    }
                }
            }
            PhaseFailure::Overflow(t) => SimError::OutputTooLarge {
                limit: MAX_TRAJECTORY_SAMPLES,
                phase,
                time_s: t,
            },
            PhaseFailure::Ode(e) => {
                let limit = match e {
                    OdeError::TooManySteps { .. } => Some(budget.step_limit()),
                    OdeError::DeadlineExceeded { .. } => Some(budget.wall_limit()),
                    _ => None,
                };
                match limit {
                    Some(limit) => SimError::BudgetExceeded {
                        limit,
                        phase,
                        time_s: rec.last.0,
                        reached,
                    },
                    None => SimError::Integration {
                        phase,
                        source: e,
                        reached,
                    },
                }
            }
        }
    }
}

/// Integrates the current phase of `sim` with `solver` from `y0` to the context's end time or
/// the first event, the recorder watching every accepted step.
pub(crate) fn integrate_phase<const N: usize, M: PhaseSystem<N>, S: Solver<N>>(
    sim: &Sim<'_>,
    model: &M,
    mut solver: S,
    y0: SVector<f64, N>,
    ctx: &PhaseContext<'_>,
    rec: &mut Recorder,
) -> Result<PhaseEnd<SVector<f64, N>>, PhaseFailure> {
    let events = Events {
        model,
        ground: ctx.ground,
        conds: ctx.conds,
        disreef_altitudes: ctx.disreef_altitudes,
        sensors: &sim.sensors,
    };
    let t_end = ctx.t_end;
    let mut last_h = 0.0;
    let mut previous: Option<StoredStep<N>> = None;
    let result = solver.integrate(model, sim.t, y0, t_end, &events, |s| {
        last_h = s.t_end() - s.t_start();
        rec.step(model, s, previous.as_ref(), t_end);
        s.store_into(&mut previous);
    });
    if let (Ok(_), Some(last)) = (&result, &previous) {
        rec.finish_phase(model, last);
    }
    let air_error = model.take_air_error();
    if let Some((t, k, value)) = rec.bad {
        return Err(PhaseFailure::Quantity(t, k, value));
    }
    if let Err(OdeError::NonFinite { t, component, .. }) = &result {
        return Err(PhaseFailure::State(*t, *component));
    }
    if let Some((h, source)) = air_error {
        return Err(PhaseFailure::Atmosphere(h, source));
    }
    if rec.overflow {
        return Err(PhaseFailure::Overflow(
            rec.rows.last().map_or(rec.last.0, |r| r.t),
        ));
    }
    let sol = result.map_err(PhaseFailure::Ode)?;
    let (t, state, stop) = match sol.stop {
        StopReason::Event(hit) => (hit.t, hit.y, Stop::Event(hit.index)),
        StopReason::ReachedEnd => (sol.t, sol.y, Stop::End),
    };
    Ok(PhaseEnd {
        t,
        state,
        stop,
        stats: sol.stats,
        last_h,
        elastic: N == 12,
    })
}

impl RunStats {
    /// Adds a phase's work.
    pub(crate) fn add(&mut self, s: &Stats, elastic: bool) {
        self.rhs_evaluations += s.rhs_evaluations;
        self.accepted_steps += s.accepted_steps;
        self.rejected_steps += s.rejected_steps;
        self.jacobian_evaluations += s.jacobian_evaluations;
        self.lu_decompositions += s.lu_decompositions;
        if elastic {
            self.elastic_steps += s.accepted_steps + s.rejected_steps;
        }
    }
}
