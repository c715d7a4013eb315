//! Errors of edl-tumsim: [`CaseError`] for bad input, [`SimError`] for a run that fails.

use edl_core::limits::format_number as num;

/// A case file that cannot be read, parsed or validated.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("cannot read case file {file}: {message}")]
    Io {
        /// File name.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// RON syntax or type error.
    #[error("{file}:{line}:{column}: {message}{}", field.as_ref().map(|f| format!(" (field `{f}`)")).unwrap_or_default())]
    Parse {
        /// File name.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The field concerned, when known.
        field: Option<String>,
        /// The parser's message.
        message: String,
    },
    /// A value that parses but is impossible (found by `validate`).
    #[error("field `{field}` = {value}: {reason}")]
    Invalid {
        /// Path of the field, e.g. `body.inertia_kg_m2.izz`.
        field: String,
        /// The offending value.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A validation error located in its file.
    #[error("{file}:{line}:{column}: field `{field}` = {value}: {reason}")]
    InvalidAt {
        /// File name.
        file: String,
        /// Line (1-based) of the field's key in the file (or of its nearest written parent).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// Path of the field.
        field: String,
        /// The offending value.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
}

impl CaseError {
    /// The field path the error is about, when known.
    pub fn field(&self) -> Option<&str> {
        match self {
            CaseError::Io { .. } => None,
            CaseError::Parse { field, .. } => field.as_deref(),
            CaseError::Invalid { field, .. } | CaseError::InvalidAt { field, .. } => Some(field),
        }
    }

    /// Attaches file, line and column to a validation error: those of the field's key in the
    /// source text, or of its nearest written parent for a defaulted field (1:1 if none).
    pub(crate) fn located(self, file: &str, text: &str) -> CaseError {
        match self {
            CaseError::Invalid {
                field,
                value,
                reason,
            } => {
                let (line, column) =
                    edl_core::source_location::locate_field(text, &field).unwrap_or((1, 1));
                CaseError::InvalidAt {
                    file: file.to_string(),
                    line,
                    column,
                    field,
                    value,
                    reason,
                }
            }
            other => other,
        }
    }
}

/// A run that could not be completed.
#[derive(Debug, thiserror::Error)]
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
