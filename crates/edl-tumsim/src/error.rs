//! Errors of edl-tumsim: [`CaseError`] for bad input (edl-core's [`edl_core::case_error`],
//! shared with ParSim), [`SimError`] for a run that fails.

use edl_core::limits::format_number as num;

/// A case file that cannot be read, parsed or accepted: edl-core's, shared with ParSim.
pub use edl_core::case_error::CaseError;

/// A run that could not be completed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The case failed validation.
    #[error("invalid case: {0}")]
    Case(#[from] CaseError),
    /// The integrator failed; the state reached is reported.
    #[error(
        "integration failed at t = {} s, altitude {} m: {source}",
        num(*.time_s),
        num(*.altitude_m)
    )]
    Integration {
        /// The integrator's error.
        source: edl_ode::OdeError,
        /// Last time reached \[s\].
        time_s: f64,
        /// Altitude at that time \[m\].
        altitude_m: f64,
    },
    /// The atmosphere model could not deliver a state at an altitude the trajectory reached.
    #[error(
        "atmosphere model failed at altitude {} m (t = {} s): {message}",
        num(*.altitude_m),
        num(*.time_s)
    )]
    Atmosphere {
        /// Altitude \[m\].
        altitude_m: f64,
        /// Time \[s\].
        time_s: f64,
        /// The model's message.
        message: String,
    },
    /// The case's atmosphere could not be built (e.g. a sounding file missing).
    #[error("cannot build the atmosphere: {message}")]
    AtmosphereSetup {
        /// The model's message.
        message: String,
    },
    /// The state or a derived output (a trajectory column, an event, a summary field) became
    /// NaN or infinite: the run fails rather than write it.
    #[error(
        "non-finite {quantity} at t = {} s in phase `{phase}` (last good state: altitude {} m)",
        num(*.time_s),
        num(*.altitude_m)
    )]
    NonFinite {
        /// What became non-finite (`mach`, `state component 3`, `max_mach.value`).
        quantity: String,
        /// The phase (`free_fall`).
        phase: String,
        /// Time \[s\].
        time_s: f64,
        /// Altitude of the last finite sample \[m\].
        altitude_m: f64,
    },
    /// The run went over its work budget (`budget.max_steps` or `budget.max_wall_time_s`).
    #[error(
        "run over its {limit} in phase `{phase}` at t = {} s (altitude {} m)",
        num(*.time_s),
        num(*.altitude_m)
    )]
    BudgetExceeded {
        /// The limit, with its field and value (`step budget (budget.max_steps = 10)`).
        limit: String,
        /// The phase (`free_fall`).
        phase: String,
        /// Time reached \[s\].
        time_s: f64,
        /// Altitude of the last sample \[m\].
        altitude_m: f64,
    },
    /// The trajectory would hold more samples than [`crate::MAX_TRAJECTORY_SAMPLES`].
    #[error(
        "the trajectory would hold {} samples (stop.end_time_s / output.output_step_s), more than the limit of {limit}; raise output.output_step_s",
        num(*.requested)
    )]
    OutputTooLarge {
        /// Samples asked for.
        requested: f64,
        /// The limit.
        limit: usize,
    },
}
