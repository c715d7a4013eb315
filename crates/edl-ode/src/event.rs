//! Event functions, their detection on each accepted step and their location on the dense output.
//!
//! After every accepted step from `t_a` to `t_b` each event function is evaluated at `t_b` and
//! compared with its value at `t_a`. Event `i` *fires* when its sign changes in the requested
//! direction (directions refer to the direction of integration: for `t_end > t0`, `Rising` is the
//! ordinary increasing crossing):
//!
//! - `Rising`: `g(t_a) < 0` and `g(t_b) ≥ 0`;
//! - `Falling`: `g(t_a) > 0` and `g(t_b) ≤ 0`;
//! - `Either`: one of the two.
//!
//! The crossing is then located on the step's continuous extension `y(t)` by the
//! Anderson–Björck variant of regula falsi (N. Anderson, Å. Björck, BIT 13 (1973) 253-264: when
//! the same end of the bracket is replaced twice in a row, the function value kept at the other
//! end is scaled by `1 − f_new/f_old`, or halved as in the Illinois method when that is not
//! positive), safeguarded by bisection when the bracket shrinks by less than half in three
//! consecutive iterations, and with trial points kept at least half the tolerance inside the
//! bracket (so that a converged end is followed by a step across the root, as in Brent's method,
//! rather than by bisection). Near a simple root the secant converges from one side while the
//! far end stays put, so the bracket does not halve although the iteration converges
//! superlinearly: the safeguard waits three iterations so as not to interrupt that (on the entry
//! benchmark 5 iterations, against 10 for the Illinois method with a two-iteration safeguard;
//! tests/events.rs counts them on smooth and convex event functions). The bracket always
//! contains the sign change; iteration stops when it is narrower than the event tolerance
//! (default 1e-10 s), and the reported time is the end of the bracket on the *far* side of the
//! crossing. Therefore `g(t_hit, y_hit)` already has its post-crossing sign (or is zero), and an
//! integration restarted from `(t_hit, y_hit)` does not fire the same event again. An event
//! function that is exactly zero at the start of an integration does not fire in the first step.
//!
//! Several events may fire in one step: they are processed in the order of their times (ties in
//! index order). Every `Record` event before the first `Stop` event is appended to
//! [`crate::Solution::recorded`]; the first `Stop` event ends the integration, its step is cut
//! there and handed to the observer as such.
//!
//! **Conditions held for a time.** An event function sees `(t, y)` only; a condition that must
//! hold for a stated time (a sensor's "for 0.5 s") needs the time it began. The event set keeps
//! it in a `Cell` and updates it in [`EventSet::observe_step`], which every accepted step calls
//! before the functions are evaluated at its end: locating the condition's start inside the
//! step there, the held-time function `g = min(t, t_end_of_hold) − t_begin − T` rises through
//! zero exactly when the condition has held for `T` (tests/events.rs,
//! `condition_held_for_a_time`).
//!
//! **Double sign changes.** Detection compares the signs at the two ends of a step only. If `g`
//! changes sign twice within one step (a brief dip below an altitude, a Mach number that rises and
//! falls again), the two crossings cancel and the event is missed. Bound the step with
//! [`crate::Options::h_max`] (or the Rk4 step) below the shortest time that `g` can spend on the
//! other side of zero; the step-size controller never exceeds it.

use nalgebra::SVector;

use crate::dense::DenseStep;
use crate::stats::Stats;

/// Which sign changes of an event function fire the event (in the direction of integration).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Both.
    Either,
}

/// What the integrator does when an event fires.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum EventAction {
    /// End the integration at the event (the caller may restart from a changed state).
    Stop,
    /// Append the event to [`crate::Solution::recorded`] and go on.
    Record,
}

/// A set of scalar event functions g_i(t, y); a zero crossing in the given direction fires event i.
///
/// A ball dropped from 10 m (`x'' = −9.81`) hits the ground at `t = √(2·10/9.81)`; a `Stop`
/// event on `g = x`, `Falling`, ends the integration there (to the event tolerance, 1e-10 s),
/// just past the crossing:
///
/// ```
/// use edl_ode::{Direction, Dopri5, EventAction, EventSet, Options, Solver, StopReason};
/// use nalgebra::{SVector, Vector2};
///
/// struct Ground;
/// impl EventSet<2> for Ground {
///     fn len(&self) -> usize { 1 }
///     fn value(&self, _i: usize, _t: f64, y: &SVector<f64, 2>) -> f64 { y[0] }
///     fn direction(&self, _i: usize) -> Direction { Direction::Falling }
///     fn action(&self, _i: usize) -> EventAction { EventAction::Stop }
/// }
///
/// let fall = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -9.81);
/// let sol = Dopri5::new(Options::new(1e-10, 1e-10))
///     .integrate(&fall, 0.0, Vector2::new(10.0, 0.0), 5.0, &Ground, |_| {})
///     .unwrap();
/// let StopReason::Event(hit) = sol.stop else { panic!("no impact") };
/// assert_eq!(hit.index, 0);
/// assert!((hit.t - (20.0_f64 / 9.81).sqrt()).abs() < 1e-9);
/// assert!(hit.y[0] <= 0.0 && hit.y[0] > -1e-8);
/// ```
pub trait EventSet<const N: usize> {
    /// Number of event functions.
    fn len(&self) -> usize;
    /// True if there is no event function.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The value of event function `index` at `(t, y)`.
    fn value(&self, index: usize, t: f64, y: &SVector<f64, N>) -> f64;
    /// The crossing direction that fires event `index`.
    fn direction(&self, index: usize) -> Direction;
    /// What to do when event `index` fires.
    fn action(&self, index: usize) -> EventAction;
    /// Called with every accepted step, before the event functions are evaluated at its end.
    /// The default does nothing. An event set whose functions depend on the path and not only
    /// on `(t, y)` (a condition that must hold for a stated time) keeps that state in a `Cell`
    /// and updates it here from the step's dense output, so that its functions are evaluated
    /// at the step's end and located inside the step with the state the step produced. Not
    /// called for rejected steps; a step cut at a `Stop` event has been seen whole.
    #[inline]
    fn observe_step(&self, _step: &DenseStep<'_, N>) {}
}

/// The empty event set.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoEvents;

impl<const N: usize> EventSet<N> for NoEvents {
    fn len(&self) -> usize {
        0
    }
    fn value(&self, _index: usize, _t: f64, _y: &SVector<f64, N>) -> f64 {
        0.0
    }
    fn direction(&self, _index: usize) -> Direction {
        Direction::Either
    }
    fn action(&self, _index: usize) -> EventAction {
        EventAction::Record
    }
}

/// An event that fired: which one, when, and the state then.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index of the event function in its [`EventSet`].
    pub index: usize,
    /// Time of the event \[s\] (just past the crossing, within the event tolerance).
    pub t: f64,
    /// State at `t`, from the continuous extension.
    pub y: SVector<f64, N>,
}

/// Why an integration ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopReason<const N: usize> {
    /// `t_end` was reached.
    ReachedEnd,
    /// A Stop event fired.
    Event(EventHit<N>),
}

/// Per-integration event bookkeeping: the values at the start of the current step and the roots
/// found in it. Allocated once per `integrate` call, never per step.
#[derive(Debug)]
pub(crate) struct EventTracker {
    g_prev: Vec<f64>,
    g_new: Vec<f64>,
    root: Vec<f64>,
    tol: f64,
    /// +1 forward, -1 backward.
    dir: f64,
}

impl EventTracker {
    pub(crate) fn new<const N: usize, E: EventSet<N>>(
        events: &E,
        t0: f64,
        y0: &SVector<f64, N>,
        tol: f64,
        dir: f64,
    ) -> Self {
        let n = events.len();
        let g_prev = (0..n).map(|i| events.value(i, t0, y0)).collect();
        Self {
            g_prev,
            g_new: vec![0.0; n],
            root: vec![f64::NAN; n],
            tol,
            dir,
        }
    }

    /// Handles one accepted step: detects the crossings, locates them, records `Record` events
    /// before the first `Stop` event, calls the observer with the (possibly cut) step and returns
    /// the `Stop` event, if any. `Err(component)`: the dense output at an event is not finite.
    #[inline]
    pub(crate) fn after_step<const N: usize, E: EventSet<N>, O: FnMut(&DenseStep<'_, N>)>(
        &mut self,
        events: &E,
        step: &DenseStep<'_, N>,
        recorded: &mut Vec<EventHit<N>>,
        stats: &mut Stats,
        observer: &mut O,
    ) -> Result<Option<EventHit<N>>, usize> {
        if self.g_prev.is_empty() {
            observer(step);
            return Ok(None);
        }
        self.after_step_with_events(events, step, recorded, stats, observer)
    }

    #[inline(never)]
    fn after_step_with_events<const N: usize, E: EventSet<N>, O: FnMut(&DenseStep<'_, N>)>(
        &mut self,
        events: &E,
        step: &DenseStep<'_, N>,
        recorded: &mut Vec<EventHit<N>>,
        stats: &mut Stats,
        observer: &mut O,
    ) -> Result<Option<EventHit<N>>, usize> {
        events.observe_step(step);
        let n = self.g_prev.len();
        let mut any = false;
        for i in 0..n {
            let g0 = self.g_prev[i];
            let g1 = events.value(i, step.t_end, &step.y_end);
            self.g_new[i] = g1;
            let rising = g0 < 0.0 && g1 >= 0.0;
            let falling = g0 > 0.0 && g1 <= 0.0;
            let fires = match events.direction(i) {
                Direction::Rising => rising,
                Direction::Falling => falling,
                Direction::Either => rising || falling,
            };
            self.root[i] = if fires {
                any = true;
                self.locate(events, i, step, g0, g1, stats)
            } else {
                f64::NAN
            };
        }
        core::mem::swap(&mut self.g_prev, &mut self.g_new);
        if !any {
            observer(step);
            return Ok(None);
        }
        // Process the roots in time order (ties: lower index first).
        loop {
            let mut best: Option<usize> = None;
            for i in 0..n {
                let r = self.root[i];
                if r.is_nan() {
                    continue;
                }
                match best {
                    Some(b) if (r - self.root[b]) * self.dir >= 0.0 => {}
                    _ => best = Some(i),
                }
            }
            let Some(i) = best else { break };
            let t = self.root[i];
            self.root[i] = f64::NAN;
            let hit = EventHit {
                index: i,
                t,
                y: step.interpolate(t),
            };
            if let Some(component) = hit.y.iter().position(|v| !v.is_finite()) {
                return Err(component);
            }
            match events.action(i) {
                EventAction::Record => recorded.push(hit),
                EventAction::Stop => {
                    observer(&step.cut(hit.t, hit.y));
                    return Ok(Some(hit));
                }
            }
        }
        observer(step);
        Ok(None)
    }

    /// Anderson–Björck regula falsi on g(t, y(t)) over the step, `g0`, `g1` of opposite signs
    /// (or `g1 = 0`).
    fn locate<const N: usize, E: EventSet<N>>(
        &self,
        events: &E,
        i: usize,
        step: &DenseStep<'_, N>,
        g0: f64,
        g1: f64,
        stats: &mut Stats,
    ) -> f64 {
        // `a` stays on the pre-crossing side (sign of g0, never zero), `b` on the far side.
        let (mut a, mut fa, mut b, mut fb) = (step.t_start, g0, step.t_end, g1);
        if fb == 0.0 {
            return b;
        }
        let tol = self
            .tol
            .max(4.0 * f64::EPSILON * step.t_start.abs().max(step.t_end.abs()));
        let pre_sign = g0.signum();
        // Which side was retained in the last iteration: -1 a, +1 b, 0 none.
        let mut last_kept = 0i8;
        let mut slow = 0u8;
        for _ in 0..200 {
            let width = (b - a).abs();
            if width <= tol {
                break;
            }
            let mut t = if slow >= 3 {
                slow = 0;
                0.5 * (a + b)
            } else {
                b - fb * (b - a) / (fb - fa)
            };
            if !t.is_finite() {
                t = 0.5 * (a + b);
            }
            // Stay at least tol/2 inside both ends (width > tol here): when the secant has
            // converged onto one end (or rounding puts it on or past an end), this steps across
            // the root and collapses the bracket (Brent's minimal step) instead of bisecting.
            // (max/min rather than `clamp`, which panics if rounding makes the two bounds cross
            // when the width is within an ulp of tol; then t = hi − tol/2, still inside.)
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            t = t.max(lo + 0.5 * tol).min(hi - 0.5 * tol);
            if t == a || t == b {
                break;
            }
            let ft = events.value(i, t, &step.interpolate(t));
            stats.root_iterations += 1;
            if ft == 0.0 {
                return t;
            }
            // Anderson–Björck: when the same end is replaced twice in a row, the value at the
            // retained end is scaled by m = 1 − f(t)/f(replaced end) (by ½ if m ≤ 0), so that
            // the next secant moves towards it.
            if ft.signum() == pre_sign {
                if last_kept == 1 {
                    let m = 1.0 - ft / fa;
                    fb *= if m > 0.0 { m } else { 0.5 };
                }
                a = t;
                fa = ft;
                last_kept = 1;
            } else {
                if last_kept == -1 {
                    let m = 1.0 - ft / fb;
                    fa *= if m > 0.0 { m } else { 0.5 };
                }
                b = t;
                fb = ft;
                last_kept = -1;
            }
            if (b - a).abs() > 0.5 * width {
                slow += 1;
            } else {
                slow = 0;
            }
        }
        b
    }
}
