//! Errors of edl-flight: [`CaseError`] for bad input (edl-core's, shared with both simulators),
//! [`FlightError`] for a flight that fails.

use edl_core::limits::format_number as num;

pub use edl_core::case_error::CaseError;

/// A flight that could not be completed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FlightError {
    /// The case failed validation.
    #[error("invalid case: {0}")]
    Case(#[from] CaseError),
    /// The 6DOF phase failed (boxed: the error stays small for the callers' `Result`s).
    #[error("free fall (TumSim): {0}")]
    FreeFall(Box<edl_tumsim::SimError>),
    /// The canopy phases failed (boxed, as above).
    #[error("under the canopies (ParSim): {0}")]
    Canopies(Box<edl_parsim::SimError>),
    /// The body reached the ground before the hand-off event.
    #[error(
        "the body reached the ground at t = {} s, {} m/s, before the hand-off (stages[0].trigger)",
        num(*.time_s),
        num(*.speed_m_s)
    )]
    LandedBeforeHandoff {
        /// Impact time \[s\].
        time_s: f64,
        /// Impact speed \[m/s\].
        speed_m_s: f64,
    },
    /// The free fall reached `integration.max_time_s` without the hand-off event.
    #[error(
        "no hand-off: the free fall reached t = {} s (integration.max_time_s) at {} m without \
         its trigger (stages[0].trigger)",
        num(*.time_s),
        num(*.altitude_m)
    )]
    NoHandoff {
        /// Time reached \[s\].
        time_s: f64,
        /// Altitude reached \[m\].
        altitude_m: f64,
    },
    /// A summary number came out non-finite (never expected: the phases check theirs).
    #[error("non-finite summary field `{field}` (flight ending at t = {} s)", num(*.time_s))]
    NonFinite {
        /// The summary field's path.
        field: String,
        /// The landing time \[s\].
        time_s: f64,
    },
}
