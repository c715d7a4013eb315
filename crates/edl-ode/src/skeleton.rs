//! The step skeleton shared by the four methods: what an `integrate` call does around the
//! method's own arithmetic.
//!
//! Every method's `integrate` has the same frame:
//!
//! 1. **Set-up** ([`call_direction`], [`adaptive_setup`]): validate the options and the call,
//!    return at once for `t_end == t0` ([`empty_solution`]), find the direction `dir = ±1` and
//!    the effective `h_max = min(options.h_max, |t_end − t0|)` (Hairer's default);
//!    `f(t0, y0)` ([`first_derivative`]) and the first step ([`initial_step`]: given, or Hairer's
//!    HINIT).
//! 2. **Per accepted step** ([`Run::accept`]): count it, hand the [`DenseStep`] to the event
//!    tracker (which locates crossings on the dense output, records `Record` events and calls
//!    the observer), add the right-hand sides the dense output evaluated on demand (DOP853's
//!    three extra stages), and end at a `Stop` event.
//! 3. **End** ([`Run::reached_end`]): the [`Solution`] at `t_end` with the work counters and the
//!    recorded events.
//!
//! The two adaptive explicit Runge–Kutta methods (Dopri5, Dop853) also share the bookkeeping of
//! Hairer's step-size control ([`RkSteps`]): the budget checks at the top of every step (at most
//! `max_steps` steps, the wall-clock deadline, `h` neither below `h_min` nor lost in the rounding
//! of `t`), the last step stretched or cut to hit `t_end` when `t + 1.01 h` passes it, the new
//! step bounded by `h_max` and not growing right after a rejection, and the counting of
//! rejections.
//!
//! What stays in each method, and why:
//! - the stages, the error norm and the step-size *factor*: they are the method (Dopri5's FSAL
//!   stage `k7` becomes the next `k1`, with a PI controller on `err^0.17`; DOP853's two
//!   embedded estimates combined into one norm, an extra evaluation `f(t + h, y1)` after an
//!   accepted step, `err^(1/8)`), and each is written for the latency of its own step (see
//!   `common`);
//! - Rk4 has no step-size control: it takes the grid `t0 + i·h` and shares only the set-up, the
//!   budget of [`StepLimits`] and [`Run`];
//! - Bdf's step loop is a different machine: the step size and order act on a table of backward
//!   differences (rescaled on every change), a rejection comes from a failed Newton iteration
//!   or from the error test, the Jacobian and the LU factorisation are kept across steps, and
//!   the step is cut to `t_end` rather than stretched; it shares the set-up and [`Run`].
//!
//! All of it is `#[inline(always)]` (the rare paths `#[cold]`), so the shared code compiles to
//! what each loop had written out: the same instructions, the same results to the bit (the
//! snapshot tests), the same speed (benches/README.md).

use nalgebra::SVector;

use crate::common::initial_step;
use crate::common::{UROUND, bounded_by_h_max, step_to_end};
use crate::dense::DenseStep;
use crate::event::{EventHit, EventSet, EventTracker, StopReason};
use crate::options::{Options, StepLimits, first_non_finite, validate_call};
use crate::stats::{Solution, Stats};
use crate::{OdeError, OdeSystem};

// ------------------------------------------------------------------------------------------
// Set-up.
// ------------------------------------------------------------------------------------------

/// Checks the call (finite `t0`, `t_end`, `y0`) and returns the direction of integration (+1
/// forward, −1 backward), or `None` for the empty interval `t_end == t0`.
pub(crate) fn call_direction<const N: usize>(
    t0: f64,
    y0: &SVector<f64, N>,
    t_end: f64,
) -> Result<Option<f64>, OdeError> {
    validate_call(t0, y0, t_end)?;
    if t_end == t0 {
        return Ok(None);
    }
    Ok(Some(if t_end > t0 { 1.0 } else { -1.0 }))
}

/// The set-up of the adaptive methods: validates the options and the call and returns the
/// direction and the effective `h_max = min(options.h_max, |t_end − t0|)` (Hairer's default
/// `h_max` is `|t_end − t0|`), or `None` for the empty interval.
pub(crate) fn adaptive_setup<const N: usize>(
    opt: &Options<N>,
    t0: f64,
    y0: &SVector<f64, N>,
    t_end: f64,
) -> Result<Option<(f64, f64)>, OdeError> {
    opt.validate()?;
    Ok(call_direction(t0, y0, t_end)?.map(|dir| (dir, opt.h_max.min((t_end - t0).abs()))))
}

/// The trivial result of an integration over an empty interval.
pub(crate) fn empty_solution<const N: usize>(t0: f64, y0: SVector<f64, N>) -> Solution<N> {
    Solution {
        t: t0,
        y: y0,
        stop: StopReason::ReachedEnd,
        recorded: Vec::new(),
        stats: Stats::default(),
    }
}

/// `f(t, y)`, counted as one evaluation; a non-finite component is an error (with `h = 0`).
pub(crate) fn first_derivative<const N: usize, S: OdeSystem<N>>(
    system: &S,
    t: f64,
    y: &SVector<f64, N>,
    stats: &mut Stats,
) -> Result<SVector<f64, N>, OdeError> {
    let f = system.rhs(t, y);
    stats.rhs_evaluations += 1;
    match first_non_finite(&f) {
        Some(component) => Err(OdeError::NonFinite {
            t,
            h: 0.0,
            component,
        }),
        None => Ok(f),
    }
}

// ------------------------------------------------------------------------------------------
// Accepted steps, events, the result.
// ------------------------------------------------------------------------------------------

/// What every method keeps through one `integrate` call besides its own state: the events and
/// their tracker, the observer, the `Record` events found so far and the work counters.
pub(crate) struct Run<'e, const N: usize, E, O> {
    events: &'e E,
    observer: O,
    tracker: EventTracker,
    recorded: Vec<EventHit<N>>,
    /// The work counters; the methods count their evaluations and rejections here.
    pub(crate) stats: Stats,
}

impl<'e, const N: usize, E: EventSet<N>, O: FnMut(&DenseStep<'_, N>)> Run<'e, N, E, O> {
    /// The start at `(t0, y0)`: the event functions are evaluated there (their signs at the
    /// start of the first step); `tol` is the event tolerance, `dir` the direction.
    pub(crate) fn new(
        events: &'e E,
        observer: O,
        t0: f64,
        y0: &SVector<f64, N>,
        tol: f64,
        dir: f64,
    ) -> Self {
        Self {
            events,
            observer,
            tracker: EventTracker::new(events, t0, y0, tol, dir),
            recorded: Vec::new(),
            stats: Stats::default(),
        }
    }

    /// An accepted step of size `h`: counts it, hands `step` to the events and the observer,
    /// adds the evaluations its dense output made, and returns the final [`Solution`] at a Stop
    /// event (taking the recorded events), `None` when integration goes on. A non-finite event
    /// function is [`OdeError::NonFinite`].
    #[inline(always)]
    pub(crate) fn accept(
        &mut self,
        step: &DenseStep<'_, N>,
        h: f64,
    ) -> Result<Option<Solution<N>>, OdeError> {
        self.stats.accepted_steps += 1;
        let hit = self.tracker.after_step(
            self.events,
            step,
            &mut self.recorded,
            &mut self.stats,
            &mut self.observer,
        );
        self.stats.rhs_evaluations += step.interp.evaluations();
        match hit {
            Err(component) => Err(OdeError::NonFinite {
                t: step.t_start,
                h,
                component,
            }),
            Ok(None) => Ok(None),
            Ok(Some(hit)) => Ok(Some(Solution {
                t: hit.t,
                y: hit.y,
                stop: StopReason::Event(hit),
                recorded: core::mem::take(&mut self.recorded),
                stats: self.stats,
            })),
        }
    }

    /// The solution at `t_end`.
    #[inline(always)]
    pub(crate) fn reached_end(self, t: f64, y: SVector<f64, N>) -> Solution<N> {
        Solution {
            t,
            y,
            stop: StopReason::ReachedEnd,
            recorded: self.recorded,
            stats: self.stats,
        }
    }
}

// ------------------------------------------------------------------------------------------
// The step-size bookkeeping of the adaptive explicit Runge–Kutta methods.
// ------------------------------------------------------------------------------------------

/// Hairer's step-size bookkeeping in DOPRI5 and DOP853 (everything but the factor by which the
/// step changes): the current step `h`, whether the previous attempt was rejected, whether this
/// is the last step, the step count and the budget.
pub(crate) struct RkSteps {
    t_end: f64,
    dir: f64,
    h_max: f64,
    h: f64,
    reject: bool,
    last: bool,
    nstep: usize,
    limits: StepLimits,
}

impl RkSteps {
    /// The start of DOPRI5 and DOP853 at `(t0, y0)`: the [`Run`], `f(t0, y0)` (the first
    /// stage, [`first_derivative`]) and the bookkeeping with the first step by
    /// [`initial_step`] (HINIT of order `iord` unless given).
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    #[inline(always)]
    pub(crate) fn start<'e, const N: usize, S, E, O>(
        system: &S,
        opt: &Options<N>,
        events: &'e E,
        observer: O,
        t0: f64,
        y0: &SVector<f64, N>,
        t_end: f64,
        dir: f64,
        h_max: f64,
        iord: i32,
    ) -> Result<(Run<'e, N, E, O>, SVector<f64, N>, Self), OdeError>
    where
        S: OdeSystem<N>,
        E: EventSet<N>,
        O: FnMut(&DenseStep<'_, N>),
    {
        let mut run = Run::new(events, observer, t0, y0, opt.event_tolerance_s, dir);
        let f0 = first_derivative(system, t0, y0, &mut run.stats)?;
        let h = initial_step(system, opt, t0, y0, &f0, dir, iord, h_max, &mut run.stats);
        let steps = Self {
            t_end,
            dir,
            h_max,
            h,
            reject: false,
            last: false,
            nstep: 0,
            limits: opt.step_limits(),
        };
        Ok((run, f0, steps))
    }

    /// The top of a step from `t`: the budget and step-size checks ([`check_step`]), then the
    /// last step stretched or cut to end at `t_end` when `t + 1.01 h` passes it. Returns `h`.
    #[inline(always)]
    pub(crate) fn begin<const N: usize>(
        &mut self,
        opt: &Options<N>,
        t: f64,
    ) -> Result<f64, OdeError> {
        check_step(opt, &mut self.limits, self.nstep, t, self.h)?;
        if (t + 1.01 * self.h - self.t_end) * self.dir > 0.0 {
            // A call, so that this test stays a branch (see `step_to_end`).
            self.h = step_to_end(t, self.t_end);
            self.last = true;
        }
        self.nstep += 1;
        Ok(self.h)
    }

    /// Whether the step begun last is the last one.
    #[inline(always)]
    pub(crate) fn last(&self) -> bool {
        self.last
    }

    /// The end of the step begun last: `t_end` itself for the last step, else `t + h`.
    #[inline(always)]
    pub(crate) fn step_end(&self, tph: f64) -> f64 {
        if self.last { self.t_end } else { tph }
    }

    /// After an accepted step: the next step `h_new`, bounded by `h_max`, and not larger than
    /// `|h|` right after a rejection (Hairer).
    #[inline(always)]
    pub(crate) fn accepted(&mut self, h_new: f64) {
        let mut h_new = h_new;
        if h_new.abs() > self.h_max {
            // A call, so that this test stays a branch (see `bounded_by_h_max`).
            h_new = bounded_by_h_max(self.dir, self.h_max);
        }
        if self.reject {
            h_new = self.dir * h_new.abs().min(self.h.abs());
        }
        self.h = h_new;
        self.reject = false;
    }

    /// After a rejected step: retry with `h · max(factor, fac1)` (a NaN factor gives `fac1`);
    /// counted in `stats`.
    #[inline(always)]
    pub(crate) fn rejected(&mut self, factor: f64, fac1: f64, stats: &mut Stats) {
        self.h *= if factor > fac1 { factor } else { fac1 };
        self.reject = true;
        self.last = false;
        stats.rejected_steps += 1;
    }
}

/// The checks at the top of every step of the explicit Runge–Kutta methods (Hairer): the step
/// limits (at most `max_steps` steps, the wall-clock deadline; [`StepLimits`]), and a step `h`
/// neither below `h_min` nor lost in the rounding of `t` (`0.1·|h| ≤ UROUND·|t|`). The tests are
/// combined into one branch (taken in a healthy run only where the clock is read); which one
/// fired is sorted out by [`step_error`].
#[inline(always)]
fn check_step<const N: usize>(
    opt: &Options<N>,
    limits: &mut StepLimits,
    nstep: usize,
    t: f64,
    h: f64,
) -> Result<(), OdeError> {
    let failed = limits.due(nstep) | step_too_small(opt, t, h);
    if failed {
        return step_error(opt, limits, nstep, t, h);
    }
    Ok(())
}

/// A step `h` below `h_min` or lost in the rounding of `t` (`0.1·|h| ≤ UROUND·|t|`).
#[inline(always)]
fn step_too_small<const N: usize>(opt: &Options<N>, t: f64, h: f64) -> bool {
    (0.1 * h.abs() <= t.abs() * UROUND) | (h.abs() < opt.h_min)
}

/// The outcome of a fired [`check_step`]: too many steps first, then the step size, then the
/// deadline (`Ok` when only the clock was due and the deadline has not passed).
#[cold]
#[inline(never)]
fn step_error<const N: usize>(
    opt: &Options<N>,
    limits: &mut StepLimits,
    nstep: usize,
    t: f64,
    h: f64,
) -> Result<(), OdeError> {
    if nstep < opt.max_steps && step_too_small(opt, t, h) {
        return Err(OdeError::StepSizeUnderflow { t, h });
    }
    if limits.due(nstep) {
        limits.check(nstep, t, h)?;
    }
    Ok(())
}
