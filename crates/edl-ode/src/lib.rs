//! # edl-ode: integrators with dense output and event location
//!
//! Integrators for `dy/dt = f(t, y)` with a fixed-size state `y ∈ ℝᴺ`
//! (`nalgebra::SVector<f64, N>`): no allocation and no dynamic dispatch per step (the system, the
//! events and the observer are generic parameters; work arrays live on the stack). The crate knows
//! nothing of physics.
//!
//! | method | order | error estimate | dense output | use |
//! |---|---|---|---|---|
//! | [`Dopri5`] | 5(4) | embedded 4th order | 4th order (Hairer's CONTD5) | non-stiff, moderate accuracy (MATLAB `ode45`) |
//! | [`Dop853`] | 8(5,3) | embedded 5th and 3rd order | 7th order (Hairer's CONTD8) | non-stiff, high accuracy |
//! | [`Rk4`] | 4 | none (fixed step) | cubic Hermite, 3rd order | reference runs, NASA check-case style |
//! | [`Bdf`] | 1-5 | from the backward differences | interpolating polynomial | stiff (MATLAB `ode15s`) |
//!
//! Dopri5 and Dop853 follow Hairer's Fortran codes DOPRI5 and DOP853 (E. Hairer, S. P. Nørsett,
//! G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993, section II.5
//! and the codes distributed with it) step for step: the same stages, error norms, step-size
//! controller and initial step, hence the same step counts (the tests check Hairer's published
//! counts on the Arenstorf orbit).
//!
//! ## Example
//! The harmonic oscillator `x'' = −x` from `x = 1, x' = 0` has the closed form
//! `x = cos t`, `x' = −sin t`; Dopri5 at `rtol = atol = 1e-10` reaches `t = 10` within 1e-8 and
//! its dense output, sampled on a grid of 0.5, stays as close:
//!
//! ```
//! use edl_ode::{grid_times_in, Dopri5, NoEvents, Options, Solver, StopReason};
//! use nalgebra::Vector2;
//!
//! let oscillator = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -y[0]);
//! let mut worst: f64 = 0.0;
//! let sol = Dopri5::new(Options::new(1e-10, 1e-10))
//!     .integrate(&oscillator, 0.0, Vector2::new(1.0, 0.0), 10.0, &NoEvents, |step| {
//!         for t in grid_times_in(0.0, 0.5, 10.0, step.t_start(), step.t_end()) {
//!             worst = worst.max((step.interpolate(t)[0] - t.cos()).abs());
//!         }
//!     })
//!     .expect("a smooth problem integrates");
//! assert_eq!(sol.stop, StopReason::ReachedEnd);
//! assert_eq!(sol.t, 10.0);
//! assert!((sol.y[0] - 10.0_f64.cos()).abs() < 1e-8);
//! assert!((sol.y[1] + 10.0_f64.sin()).abs() < 1e-8);
//! assert!(worst < 1e-8, "dense output error {worst}");
//! ```
//!
//! ## Usage
//! Every method implements [`Solver`]: `integrate(system, t0, y0, t_end, events, observer)`.
//! `t_end < t0` integrates backwards (Dopri5, Dop853, Rk4 and Bdf alike); `t_end == t0` returns at
//! once. The observer is called after every accepted step with a [`DenseStep`], whose
//! [`DenseStep::interpolate`] evaluates the method's continuous extension; [`grid_times_in`] gives
//! the output times `t0 + i·dt` within a step. Events (see [`event`] for the exact rules) are
//! scalar functions `g(t, y)` with a [`Direction`] and an [`EventAction`]; a `Stop` event ends the
//! integration at its root, located to 1e-10 s on the dense output, and the caller restarts from a
//! changed state by calling `integrate` again from `(hit.t, new_y)`.
//!
//! **Events in short** (details in [`event`]): a crossing is detected by the sign of `g` at the
//! two ends of each accepted step and located on the step's dense output to the event tolerance
//! (Anderson–Björck regula falsi with bisection safeguard); the reported time lies just past the
//! crossing, so a restart from the returned state does not fire the same event again. Several
//! events in one step are handled in time order. A function that changes sign twice within one
//! step is not seen: bound the step with [`Options::h_max`] (or the Rk4 step) below the
//! shortest excursion that must not be missed. A condition that must *hold for a time* before
//! its event fires is a [`HeldCondition`], updated from each accepted step through
//! [`EventSet::observe_step`].
//!
//! **Work counters** ([`Stats`]) follow Hairer's conventions (documented per method); the
//! tests snapshot them, so that any change to a step-size controller shows.
//!
//! ## Errors
//! Step size underflow, too many steps, a passed wall-clock deadline ([`Options::deadline`],
//! read every [`DEADLINE_CHECK_INTERVAL`] steps between steps), and a non-finite state or derivative are typed errors
//! ([`OdeError`]) carrying the time, the step size and (for non-finite values) the component. A
//! NaN never reaches a result.
//!
//! ## Structure
//! The four methods share their step skeleton (module `skeleton`: set-up and validation, the
//! first step, the budget of steps and time, the hand-over of each accepted step to the events
//! and the observer, the result; for Dopri5 and Dop853 also the bookkeeping of Hairer's step-size
//! control); each method's module keeps only its stages, error estimate and step-size factor
//! (and Bdf its Newton iteration and difference table), and says why.
//!
//! ## Linear algebra
//! [`Bdf`] factors its Newton matrix with the fixed-size partial-pivoting LU of [`linalg`]
//! (nalgebra's `LU` needs bounds a generic `const N` cannot meet); benches/README.md compares it
//! with nalgebra's fixed-size LU and faer's dynamic LU.
#![warn(missing_docs)]

mod bdf;
mod common;
mod dense;
mod dop853;
mod dopri5;
mod error;
pub mod event;
mod grid;
mod held;
pub mod linalg;
mod options;
mod power;
mod rk4;
mod skeleton;
mod stats;

use nalgebra::SVector;

pub use bdf::Bdf;
pub use dense::{DenseStep, StoredStep};
pub use dop853::Dop853;
pub use dopri5::Dopri5;
pub use error::OdeError;
pub use event::{Direction, EventAction, EventHit, EventSet, NoEvents, StopReason};
pub use grid::grid_times_in;
pub use held::HeldCondition;
pub use options::{
    DEADLINE_CHECK_INTERVAL, DEFAULT_EVENT_TOLERANCE_S, OdeSystem, Options, Tolerances,
};
pub use rk4::Rk4;
pub use stats::{Solution, Stats};

/// An integrator.
pub trait Solver<const N: usize> {
    /// Integrates from `(t0, y0)` to `t_end`, calling `observer` after every accepted step.
    ///
    /// `t_end < t0` integrates backwards; `t_end == t0` returns `y0` at once without calling the
    /// observer. Stops at `t_end` or at the first Stop event (located to the event tolerance,
    /// 1e-10 s by default, on the dense output); Record events are collected in
    /// [`Solution::recorded`]. The options are validated first ([`OdeError::InvalidOptions`]).
    fn integrate<S: OdeSystem<N>, E: EventSet<N>, O: FnMut(&DenseStep<'_, N>)>(
        &mut self,
        system: &S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        events: &E,
        observer: O,
    ) -> Result<Solution<N>, OdeError>;
}

/// Closures `Fn(f64, &SVector) -> SVector` are systems without an analytic Jacobian.
impl<const N: usize, F> OdeSystem<N> for F
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        self(t, y)
    }
}
