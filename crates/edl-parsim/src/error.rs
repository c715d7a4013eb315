//! The crate's error types: [`CaseError`] for bad case files (edl-core's
//! [`edl_core::case_error`], shared with TumSim), [`SimError`] for runs that cannot finish.

use std::fmt;

/// Where in a case file a problem sits (file, 1-based line and column when known); the file
/// is `<case>` for a case built in code.
pub use edl_core::source_location::SourceLocation as Location;

/// A case file that cannot be read, parsed or accepted: edl-core's, shared with TumSim.
pub use edl_core::case_error::CaseError;
/// How a rejected value is printed in a [`CaseError::Invalid`].
pub(crate) use edl_core::case_error::ValueText;

/// The state reached when a run stopped, for error reports.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StateReached {
    /// Time \[s\].
    pub time_s: f64,
    /// Geometric altitude \[m\].
    pub altitude_m: f64,
    /// Ground range \[m\].
    pub range_m: f64,
    /// Speed \[m/s\].
    pub speed_m_s: f64,
}

impl fmt::Display for StateReached {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use edl_core::limits::format_number as num;
        write!(
            f,
            "t = {} s, altitude {} m, range {} m, speed {} m/s",
            num(self.time_s),
            num(self.altitude_m),
            num(self.range_m),
            num(self.speed_m_s)
        )
    }
}

/// A run that could not finish.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The case failed validation.
    #[error("invalid case: {0}")]
    Case(#[from] CaseError),
    /// No landing before the time limit.
    #[error(
        "no landing before the time limit of {} s; state reached: {reached}",
        edl_core::limits::format_number(*.max_time_s)
    )]
    NoLanding {
        /// The limit (`integration.max_time_s`).
        max_time_s: f64,
        /// Where the body was.
        reached: StateReached,
    },
    /// The integrator failed (step size underflow, too many steps, non-finite state).
    #[error("integration failed in phase `{phase}` ({source}); last good state: {reached}")]
    Integration {
        /// The phase being integrated.
        phase: String,
        /// The integrator's error.
        source: edl_ode::OdeError,
        /// The last accepted state.
        reached: StateReached,
    },
    /// The atmosphere model could not be evaluated.
    #[error(
        "atmosphere model failed at altitude {} m ({source}); last good state: {reached}",
        edl_core::limits::format_number(*.altitude_m)
    )]
    Atmosphere {
        /// The altitude asked for.
        altitude_m: f64,
        /// The model's error.
        #[source]
        source: edl_atmos::AtmosError,
        /// The state at the start of the failing phase.
        reached: StateReached,
    },
    /// The fill time `n·D0/V` could not be formed because the speed at line stretch is zero.
    #[error(
        "stage `{stage}`: fill time n·D0/V undefined at line stretch (speed {} m/s)",
        edl_core::limits::format_number(*.speed_m_s)
    )]
    FillTimeUndefined {
        /// Stage name.
        stage: String,
        /// Speed at line stretch.
        speed_m_s: f64,
    },
    /// The run went over its work budget (`budget.max_steps` or `budget.max_wall_time_s`).
    #[error(
        "run over its {limit} in phase `{phase}` at t = {} s; last good state: {reached}",
        edl_core::limits::format_number(*.time_s)
    )]
    BudgetExceeded {
        /// The limit, with its field and value (`step budget (budget.max_steps = 10)`).
        limit: String,
        /// The phase being integrated.
        phase: String,
        /// Time reached \[s\].
        time_s: f64,
        /// The last accepted state.
        reached: StateReached,
    },
    /// The state or a derived output (trajectory row, event, summary field) became NaN or
    /// infinite: the run fails rather than write it.
    #[error(
        "non-finite {quantity} ({}) at t = {} s in phase `{phase}`; last good state: {reached}",
        edl_core::limits::format_number(*.value),
        edl_core::limits::format_number(*.time_s)
    )]
    NonFinite {
        /// What became non-finite (`force_main_N`, `state vz_m_s`, `stages[1].peak_force.force_N`).
        quantity: String,
        /// Its value (NaN, inf or -inf).
        value: f64,
        /// The phase.
        phase: String,
        /// When \[s\].
        time_s: f64,
        /// The last accepted state.
        reached: StateReached,
    },
    /// The trajectory reached [`crate::MAX_TRAJECTORY_SAMPLES`] rows before the landing.
    #[error(
        "the trajectory reached its limit of {limit} rows at t = {} s in phase `{phase}`; raise integration.output_step_s",
        edl_core::limits::format_number(*.time_s)
    )]
    OutputTooLarge {
        /// The limit.
        limit: usize,
        /// The phase being recorded.
        phase: String,
        /// Time of the last row \[s\].
        time_s: f64,
    },
}
