//! A condition that must hold for a stated time before an event fires: "the parachute bay
//! faces away from the flow within 30° for 0.5 s", as a deployment sensor's logic would say.
//!
//! An event function sees `(t, y)` only; whether a condition has held for `T` depends on when
//! it began. [`HeldCondition`] keeps that time. Given a condition function `c(t, y)` that holds
//! where `c ≤ 0`, it is updated from every accepted step ([`HeldCondition::observe`], called
//! from [`crate::EventSet::observe_step`]), and gives the event function
//!
//! ```text
//! g(t) = min(t, t_end) − t_begin − T    while a hold that began at t_begin (and ended at t_end,
//!                                       or t_end = ∞ while it lasts) is the current one,
//! g(t) = −(T + 1)                       while the condition does not hold,
//! ```
//!
//! which rises through zero exactly when the condition has held for `T` (to the event
//! tolerance), in the step in which that happens, however that step lies relative to the hold's
//! start. `g` is continuous and non-decreasing along a hold, so the event root finder locates it
//! like any other crossing.
//!
//! The start and end of a hold are found in the step by bisection on `c` along the dense output
//! (to the tolerance given to [`HeldCondition::new`]; the time reported is the first one found
//! on the holding side), comparing the signs of `c` at the step's two ends: a hold that begins
//! and ends inside one step is missed, as any double sign change (module [`crate::event`]);
//! bound the step (`Options::h_max`) below the shortest hold that matters.

use core::cell::Cell;

use nalgebra::SVector;

use crate::dense::DenseStep;

/// The bookkeeping of one condition that must hold for `duration` (module docs).
#[derive(Clone, Debug)]
pub struct HeldCondition {
    duration: f64,
    tolerance: f64,
    /// Start of the current hold; NaN while the condition does not hold.
    begin: Cell<f64>,
    /// End of the current hold inside the last step; +∞ while it lasts.
    end: Cell<f64>,
}

impl HeldCondition {
    /// A condition to be held for `duration` ≥ 0 (in the integration variable's unit), its start
    /// and end located to `tolerance` > 0. Not holding until [`HeldCondition::start`] or
    /// [`HeldCondition::observe`] finds it holds.
    pub fn new(duration: f64, tolerance: f64) -> Self {
        Self {
            duration,
            tolerance,
            begin: Cell::new(f64::NAN),
            end: Cell::new(f64::INFINITY),
        }
    }

    /// The state at the start of an integration: a condition that holds at `(t0, y0)` has held
    /// since `t0`.
    pub fn start<const N: usize>(
        &self,
        t0: f64,
        y0: &SVector<f64, N>,
        condition: impl Fn(f64, &SVector<f64, N>) -> f64,
    ) {
        let holds = condition(t0, y0) <= 0.0;
        self.begin.set(if holds { t0 } else { f64::NAN });
        self.end.set(f64::INFINITY);
    }

    /// Updates the hold from an accepted step: a hold that ended in the previous step is
    /// forgotten; a change between the step's ends is located on its dense output.
    pub fn observe<const N: usize>(
        &self,
        step: &DenseStep<'_, N>,
        condition: impl Fn(f64, &SVector<f64, N>) -> f64,
    ) {
        if self.end.get().is_finite() {
            self.begin.set(f64::NAN);
            self.end.set(f64::INFINITY);
        }
        let holding = !self.begin.get().is_nan();
        let holds_at_end = condition(step.t_end(), step.y_end()) <= 0.0;
        if holding != holds_at_end {
            let at = self.change_in(step, &condition, holds_at_end);
            if holds_at_end {
                self.begin.set(at);
            } else {
                self.end.set(at);
            }
        }
    }

    /// The event function g(t) (module docs): crosses zero, rising, when the condition has held
    /// for the duration.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        let begin = self.begin.get();
        if begin.is_nan() {
            -(self.duration + 1.0)
        } else {
            t.min(self.end.get()) - begin - self.duration
        }
    }

    /// Whether the condition holds now (after the last observed step).
    pub fn holding(&self) -> bool {
        !self.begin.get().is_nan() && self.end.get().is_infinite()
    }

    /// The time in `step` where the condition changes to `holds_at_end` (bisection; the end of
    /// the bracket on the side of `holds_at_end`).
    fn change_in<const N: usize>(
        &self,
        step: &DenseStep<'_, N>,
        condition: &impl Fn(f64, &SVector<f64, N>) -> f64,
        holds_at_end: bool,
    ) -> f64 {
        let (mut a, mut b) = (step.t_start(), step.t_end());
        // At most 200 halvings: the bracket is at the resolution of f64 long before.
        for _ in 0..200 {
            if (b - a).abs() <= self.tolerance {
                break;
            }
            let m = 0.5 * (a + b);
            if m == a || m == b {
                break;
            }
            let holds = condition(m, &step.interpolate(m)) <= 0.0;
            if holds == holds_at_end {
                b = m;
            } else {
                a = m;
            }
        }
        b
    }
}
