//! The typed errors of the integrators. Messages print numbers with at most 6 significant
//! digits (`edl_core::limits::format_number`).

use edl_core::limits::format_number as num;

/// Why an integration failed. Every variant carries the time reached and the step size in use,
/// so that a failed run can report where it stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OdeError {
    /// The step size controller asked for a step smaller than the minimum step (`h_min`), or so
    /// small that `t + h` cannot be distinguished from `t` in double precision
    /// (`0.1·|h| ≤ |t|·2.3e-16`, Hairer's test).
    #[error(
        "step size underflow at t = {} s: the controller needs |h| = {} s, below the smallest usable step",
        num(*.t),
        num(.h.abs())
    )]
    StepSizeUnderflow {
        /// Time reached \[s\].
        t: f64,
        /// The step size that was too small \[s\].
        h: f64,
    },
    /// More than `max_steps` attempted steps (accepted and rejected) in one integration.
    #[error(
        "more than {max_steps} steps before reaching the end, at t = {} s with h = {} s",
        num(*.t),
        num(*.h)
    )]
    TooManySteps {
        /// Time reached \[s\].
        t: f64,
        /// Step size in use \[s\].
        h: f64,
        /// The limit that was exceeded.
        max_steps: usize,
    },
    /// The state or the derivative has a NaN or infinite component. `t` and `h` are the start and
    /// the size of the step in which it appeared (`h = 0` for the initial state or derivative).
    #[error(
        "non-finite state or derivative (component {component}) in the step from t = {} s with h = {} s",
        num(*.t),
        num(*.h)
    )]
    NonFinite {
        /// Start of the step in which the value appeared \[s\].
        t: f64,
        /// Size of that step \[s\] (0 for the initial point).
        h: f64,
        /// Index of the first non-finite component.
        component: usize,
    },
    /// The options or the arguments of the call are impossible (negative tolerance, `h_min > h_max`,
    /// non-finite end time, ...).
    #[error("invalid integrator options: {reason}")]
    InvalidOptions {
        /// What is wrong, naming the option and its value.
        reason: String,
    },
    /// The wall-clock deadline ([`crate::Options::deadline`]) passed before the end.
    #[error(
        "wall-clock deadline passed after {steps} steps, at t = {} s with h = {} s",
        num(*.t),
        num(*.h)
    )]
    DeadlineExceeded {
        /// Time reached \[s\].
        t: f64,
        /// Step size in use \[s\].
        h: f64,
        /// Attempted steps of this integration so far.
        steps: usize,
    },
}
