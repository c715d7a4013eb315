//! The right-hand-side trait, tolerances and step-size options shared by the adaptive methods.

use std::time::Instant;

use nalgebra::{SMatrix, SVector};

use crate::error::OdeError;

/// A system of ordinary differential equations `dy/dt = f(t, y)` with a fixed-size state.
///
/// The integrators are generic over the system (static dispatch: no `dyn` call per evaluation).
pub trait OdeSystem<const N: usize> {
    /// The derivative `f(t, y)`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;
    /// Analytic Jacobian ∂f/∂y, if available (Bdf uses finite differences otherwise).
    fn jacobian(&self, _t: f64, _y: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        None
    }
}

/// Relative and absolute error tolerances, per component.
///
/// A local error `e_i` is acceptable when the root-mean-square of `e_i / sk_i` is at most 1, with
/// `sk_i = atol_i + rtol_i · max(|y_i(t)|, |y_i(t + h)|)` (Hairer's DOPRI5 and DOP853; Bdf uses
/// `|y_i(t + h)|`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances<const N: usize> {
    /// Relative tolerance of each component \[-\].
    pub rtol: SVector<f64, N>,
    /// Absolute tolerance of each component \[units of that component\].
    pub atol: SVector<f64, N>,
}

impl<const N: usize> Tolerances<N> {
    /// The same `rtol` and `atol` for every component.
    pub fn scalar(rtol: f64, atol: f64) -> Self {
        Self {
            rtol: SVector::repeat(rtol),
            atol: SVector::repeat(atol),
        }
    }

    /// Per-component tolerances.
    pub fn per_component(rtol: SVector<f64, N>, atol: SVector<f64, N>) -> Self {
        Self { rtol, atol }
    }

    /// Rejects negative or non-finite tolerances and components with both tolerances zero.
    pub fn validate(&self) -> Result<(), OdeError> {
        for i in 0..N {
            let (r, a) = (self.rtol[i], self.atol[i]);
            if !(r.is_finite() && r >= 0.0) {
                return Err(invalid(format!("rtol[{i}] = {r} must be finite and >= 0")));
            }
            if !(a.is_finite() && a >= 0.0) {
                return Err(invalid(format!("atol[{i}] = {a} must be finite and >= 0")));
            }
            if r == 0.0 && a == 0.0 {
                return Err(invalid(format!(
                    "rtol[{i}] and atol[{i}] are both 0: at least one must be positive"
                )));
            }
        }
        Ok(())
    }
}

/// Default root-finding tolerance of the event location \[s\].
pub const DEFAULT_EVENT_TOLERANCE_S: f64 = 1e-10;

/// Options of the adaptive integrators (Dopri5, Dop853, Bdf).
///
/// ```
/// use edl_ode::{Dopri5, NoEvents, OdeError, Options, Solver};
/// use nalgebra::Vector1;
///
/// let opts = Options::<1>::new(1e-8, 1e-10).with_h_max(0.1).with_max_steps(1_000);
/// assert_eq!((opts.h_max, opts.max_steps, opts.h_initial), (0.1, 1_000, None));
/// let f = |_t: f64, y: &Vector1<f64>| -y;
/// let sol = Dopri5::new(opts).integrate(&f, 0.0, Vector1::new(1.0), 2.0, &NoEvents, |_| {});
/// // Steps bounded by h_max = 0.1: at least 20 of them to cover [0, 2].
/// assert!(sol.unwrap().stats.accepted_steps >= 20);
/// // Impossible options are a typed error before any step.
/// let bad = Options::<1>::new(1e-8, 1e-10).with_h_max(-1.0);
/// let err = Dopri5::new(bad).integrate(&f, 0.0, Vector1::new(1.0), 2.0, &NoEvents, |_| {});
/// assert!(matches!(err, Err(OdeError::InvalidOptions { .. })));
/// ```
///
/// Defaults (of [`Options::new`]): `h_max = ∞` (in effect `|t_end − t0|`, as in Hairer's codes),
/// `h_min = 0`, `h_initial = None` (Hairer's initial step estimate `HINIT`), `max_steps = 100 000`,
/// `event_tolerance_s = 1e-10`, `deadline = None`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options<const N: usize> {
    /// Error tolerances.
    pub tolerances: Tolerances<N>,
    /// Largest step size \[s\] (default ∞). Bound it to make sure an event function that changes
    /// sign twice within a step cannot be missed (see the crate docs on events).
    pub h_max: f64,
    /// Smallest step size \[s\] (default 0): a step smaller than this is a
    /// [`OdeError::StepSizeUnderflow`]. The last step, shortened to hit `t_end`, is exempt.
    pub h_min: f64,
    /// First trial step \[s\] (`None`: Hairer's initial step estimate). Its sign is ignored.
    pub h_initial: Option<f64>,
    /// Most attempted steps (accepted + rejected) per integration (default 100 000).
    pub max_steps: usize,
    /// Width of the final bracket of the event root finder \[s\] (default 1e-10, raised to
    /// `4·ε·|t|` where double precision cannot resolve it).
    pub event_tolerance_s: f64,
    /// Wall-clock deadline (default none): an integration still running at this instant fails
    /// with [`OdeError::DeadlineExceeded`]. The clock is read before the first step and then
    /// every [`DEADLINE_CHECK_INTERVAL`] attempted steps, between steps (never inside the
    /// right-hand side), so that a deadline costs nothing measurable and no clock is read at all
    /// without one.
    pub deadline: Option<Instant>,
}

/// Attempted steps between two readings of the clock when [`Options::deadline`] is set.
pub const DEADLINE_CHECK_INTERVAL: usize = 64;

impl<const N: usize> Options<N> {
    /// Scalar tolerances and every other option at its default.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self::with_tolerances(Tolerances::scalar(rtol, atol))
    }

    /// Given tolerances and every other option at its default.
    pub fn with_tolerances(tolerances: Tolerances<N>) -> Self {
        Self {
            tolerances,
            h_max: f64::INFINITY,
            h_min: 0.0,
            h_initial: None,
            max_steps: 100_000,
            event_tolerance_s: DEFAULT_EVENT_TOLERANCE_S,
            deadline: None,
        }
    }

    /// Sets the largest step size \[s\].
    pub fn with_h_max(mut self, h: f64) -> Self {
        self.h_max = h;
        self
    }

    /// Sets the smallest step size \[s\].
    pub fn with_h_min(mut self, h: f64) -> Self {
        self.h_min = h;
        self
    }

    /// Sets the first trial step \[s\].
    pub fn with_h_initial(mut self, h: f64) -> Self {
        self.h_initial = Some(h);
        self
    }

    /// Sets the most attempted steps per integration.
    pub fn with_max_steps(mut self, n: usize) -> Self {
        self.max_steps = n;
        self
    }

    /// Sets the event root-finding tolerance \[s\].
    pub fn with_event_tolerance(mut self, tol_s: f64) -> Self {
        self.event_tolerance_s = tol_s;
        self
    }

    /// Sets the wall-clock deadline.
    pub fn with_deadline(mut self, deadline: Instant) -> Self {
        self.deadline = Some(deadline);
        self
    }

    /// The step limits of one integration (most steps, deadline).
    pub(crate) fn step_limits(&self) -> StepLimits {
        StepLimits::new(self.max_steps, self.deadline)
    }

    /// Rejects impossible options before any step is taken.
    pub fn validate(&self) -> Result<(), OdeError> {
        self.tolerances.validate()?;
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return Err(invalid(format!("h_max = {} must be > 0", self.h_max)));
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0) {
            return Err(invalid(format!(
                "h_min = {} must be finite and >= 0",
                self.h_min
            )));
        }
        if self.h_min > self.h_max {
            return Err(invalid(format!(
                "h_min = {} exceeds h_max = {}",
                self.h_min, self.h_max
            )));
        }
        if let Some(h) = self.h_initial {
            if !(h.is_finite() && h != 0.0) {
                return Err(invalid(format!(
                    "h_initial = {h} must be finite and non-zero"
                )));
            }
        }
        if self.max_steps == 0 {
            return Err(invalid("max_steps = 0 must be >= 1".to_string()));
        }
        validate_event_tolerance(self.event_tolerance_s)
    }
}

pub(crate) fn validate_event_tolerance(tol: f64) -> Result<(), OdeError> {
    if !(tol.is_finite() && tol > 0.0) {
        return Err(invalid(format!(
            "event_tolerance_s = {tol} must be finite and > 0"
        )));
    }
    Ok(())
}

pub(crate) fn invalid(reason: String) -> OdeError {
    OdeError::InvalidOptions { reason }
}

/// Checks the arguments common to every `integrate` call.
pub(crate) fn validate_call<const N: usize>(
    t0: f64,
    y0: &SVector<f64, N>,
    t_end: f64,
) -> Result<(), OdeError> {
    if !t0.is_finite() {
        return Err(invalid(format!("t0 = {t0} must be finite")));
    }
    if !t_end.is_finite() {
        return Err(invalid(format!("t_end = {t_end} must be finite")));
    }
    if let Some(component) = first_non_finite(y0) {
        return Err(OdeError::NonFinite {
            t: t0,
            h: 0.0,
            component,
        });
    }
    Ok(())
}

/// Index of the first NaN or infinite component, if any.
pub(crate) fn first_non_finite<const N: usize>(v: &SVector<f64, N>) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// The two limits on the work of one integration, most attempted steps and a wall-clock
/// deadline, tested by one comparison per step: `nstep >= checkpoint`, where `checkpoint` is
/// `max_steps` without a deadline, and otherwise the next step at which the clock is read
/// (0 first, then every [`DEADLINE_CHECK_INTERVAL`] steps, never beyond `max_steps`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepLimits {
    max_steps: usize,
    deadline: Option<Instant>,
    checkpoint: usize,
}

impl StepLimits {
    pub(crate) fn new(max_steps: usize, deadline: Option<Instant>) -> Self {
        StepLimits {
            max_steps,
            deadline,
            checkpoint: if deadline.is_some() { 0 } else { max_steps },
        }
    }

    /// Whether [`StepLimits::check`] must run before attempted step number `nstep` (0-based).
    #[inline(always)]
    pub(crate) fn due(&self, nstep: usize) -> bool {
        nstep >= self.checkpoint
    }

    /// The limits at attempted step `nstep`, after [`StepLimits::due`]: too many steps, the
    /// deadline passed, or `Ok` with the next checkpoint set. `t` and `h` go into the error.
    #[cold]
    #[inline(never)]
    pub(crate) fn check(&mut self, nstep: usize, t: f64, h: f64) -> Result<(), OdeError> {
        if nstep >= self.max_steps {
            return Err(OdeError::TooManySteps {
                t,
                h,
                max_steps: self.max_steps,
            });
        }
        if let Some(deadline) = self.deadline {
            if Instant::now() >= deadline {
                return Err(OdeError::DeadlineExceeded { t, h, steps: nstep });
            }
            self.checkpoint = self
                .max_steps
                .min(nstep.saturating_add(DEADLINE_CHECK_INTERVAL));
        }
        Ok(())
    }
}
