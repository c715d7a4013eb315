//! The classical fixed-step Runge–Kutta method of order 4.
//!
//! `k1 = f(t, y)`, `k2 = f(t + h/2, y + h/2 k1)`, `k3 = f(t + h/2, y + h/2 k2)`,
//! `k4 = f(t + h, y + h k3)`, `y1 = y + h/6 (k1 + 2 k2 + 2 k3 + k4)` (Kutta 1901; Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, section II.1). The steps are `t0 + i·h` (computed by
//! multiplication, not accumulated) and the last one is shortened to end exactly at `t_end`.
//! The dense output is the cubic Hermite interpolant through `(y, f)` at both ends of the step
//! (3rd order); `f(t + h, y1)` is the next step's `k1`, so the cost stays 4 evaluations per
//! step (plus one at the very end).
//!
//! Shared with the other methods (`skeleton`): the set-up, the step budget, the event handling
//! and observer call of each accepted step, the result. Its own: the fixed grid (no error
//! estimate, no step-size control, hence none of `skeleton::RkSteps`).

use std::time::Instant;

use nalgebra::SVector;

use crate::common::find_non_finite;
use crate::dense::{DenseStep, Interpolant};
use crate::event::EventSet;
use crate::options::{
    DEFAULT_EVENT_TOLERANCE_S, OdeSystem, StepLimits, first_non_finite, invalid,
    validate_event_tolerance,
};
use crate::skeleton::{Run, call_direction, empty_solution, first_derivative};
use crate::stats::Solution;
use crate::{OdeError, Solver};

/// Fixed-step classical Runge–Kutta of order 4.
///
/// The steps are `t0 + i·h`, the last one cut to end at `t_end`; the global error is `O(h⁴)`.
/// On `y' = −y`, `y(0) = 1`, up to `t = 1` (`y = e^(−1)`): 4 evaluations per step plus the
/// first, and halving the step divides the error by about 2⁴ = 16.
///
/// ```
/// use edl_ode::{NoEvents, Rk4, Solver};
/// use nalgebra::Vector1;
///
/// let f = |_t: f64, y: &Vector1<f64>| -y;
/// let error = |h: f64| {
///     let sol = Rk4::new(h)
///         .integrate(&f, 0.0, Vector1::new(1.0), 1.0, &NoEvents, |_| {})
///         .unwrap();
///     assert_eq!(sol.stats.rhs_evaluations, 1 + 4 * sol.stats.accepted_steps);
///     (sol.y[0] - (-1.0_f64).exp()).abs()
/// };
/// let (e1, e2) = (error(0.1), error(0.05));
/// assert!(e1 < 1e-6);
/// let ratio = e1 / e2;
/// assert!((14.0..18.0).contains(&ratio), "{ratio}");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Rk4 {
    step_s: f64,
    event_tolerance_s: f64,
    max_steps: usize,
    deadline: Option<Instant>,
}

impl Rk4 {
    /// A solver with step `step_s` \[s\] (its sign is ignored; checked when `integrate` is called).
    pub fn new(step_s: f64) -> Self {
        Self {
            step_s,
            event_tolerance_s: DEFAULT_EVENT_TOLERANCE_S,
            max_steps: usize::MAX,
            deadline: None,
        }
    }

    /// Sets the event root-finding tolerance \[s\] (default 1e-10).
    pub fn with_event_tolerance(mut self, tol_s: f64) -> Self {
        self.event_tolerance_s = tol_s;
        self
    }

    /// Sets the most steps per integration (default: unlimited).
    pub fn with_max_steps(mut self, n: usize) -> Self {
        self.max_steps = n;
        self
    }

    /// Sets a wall-clock deadline (default none; read as for [`crate::Options::deadline`]).
    pub fn with_deadline(mut self, deadline: Instant) -> Self {
        self.deadline = Some(deadline);
        self
    }

    /// The step \[s\].
    pub fn step(&self) -> f64 {
        self.step_s
    }
}

impl<const N: usize> Solver<N> for Rk4 {
    fn integrate<S: OdeSystem<N>, E: EventSet<N>, O: FnMut(&DenseStep<'_, N>)>(
        &mut self,
        system: &S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        events: &E,
        observer: O,
    ) -> Result<Solution<N>, OdeError> {
        let hs = self.step_s.abs();
        if !(hs.is_finite() && hs > 0.0) {
            return Err(invalid(format!(
                "Rk4 step = {} must be finite and non-zero",
                self.step_s
            )));
        }
        validate_event_tolerance(self.event_tolerance_s)?;
        let Some(dir) = call_direction(t0, &y0, t_end)? else {
            return Ok(empty_solution(t0, y0));
        };
        let mut run = Run::new(events, observer, t0, &y0, self.event_tolerance_s, dir);
        let mut t = t0;
        let mut y = y0;
        let mut k1 = first_derivative(system, t, &y, &mut run.stats)?;
        let mut i: u64 = 0;
        let mut limits = StepLimits::new(self.max_steps, self.deadline);
        loop {
            let nstep = run.stats.accepted_steps as usize;
            if limits.due(nstep) {
                limits.check(nstep, t, dir * hs)?;
            }
            i += 1;
            let mut t_new = t0 + dir * hs * i as f64;
            let last = (t_new - t_end) * dir >= -1e-12 * hs;
            if last {
                t_new = t_end;
            }
            let h = t_new - t;
            let half = 0.5 * h;
            let k2 = system.rhs(t + half, &(y + k1 * half));
            let k3 = system.rhs(t + half, &(y + k2 * half));
            let k4 = system.rhs(t_new, &(y + k3 * h));
            let y1 = y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
            let f1 = system.rhs(t_new, &y1);
            run.stats.rhs_evaluations += 4;
            if first_non_finite(&y1).is_some() || first_non_finite(&f1).is_some() {
                let component = find_non_finite(&[&y1, &f1, &k4, &k3, &k2]);
                return Err(OdeError::NonFinite { t, h, component });
            }
            let step = DenseStep {
                t_start: t,
                t_end: t_new,
                y_start: y,
                y_end: y1,
                interp: Interpolant::Hermite {
                    h,
                    y0: &y,
                    y1: &y1,
                    f0: &k1,
                    f1: &f1,
                },
            };
            if let Some(solution) = run.accept(&step, h)? {
                return Ok(solution);
            }
            t = t_new;
            y = y1;
            k1 = f1;
            if last {
                return Ok(run.reached_end(t, y));
            }
        }
    }
}
