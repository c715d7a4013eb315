//! The crate's error types: [`CaseError`] for bad case files, [`SimError`] for runs that cannot
//! finish.

use std::fmt;

/// Where in a case file a problem sits (file, 1-based line and column when known); the file
/// is `<case>` for a case built in code.
pub use edl_core::source_location::SourceLocation as Location;

/// A case file that cannot be read, parsed or accepted.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("{file}: cannot read the case file: {message}")]
    Io {
        /// The path.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// The text is not a valid `ParSimCase` (syntax, unknown or missing field, wrong type, a
    /// table that fails its own validation).
    #[error("{location}: {message} (field `{field}`)")]
    Parse {
        /// File, line and column of the error.
        location: Box<Location>,
        /// The field path at the error (`stages[1].trigger`), or `<top level>`.
        field: String,
        /// The parser's message.
        message: String,
    },
    /// A field holds a value the simulator rejects (negative mass, a trigger that can never
    /// fire, ...).
    #[error("{location}: field `{field}` = {value}: {reason}")]
    Invalid {
        /// File, line and column of the field (line/column known when parsed from text).
        location: Box<Location>,
        /// The field path, e.g. `stages[0].area_m2`.
        field: String,
        /// The offending value as text.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
}

impl CaseError {
    /// The field path the error names.
    pub fn field(&self) -> Option<&str> {
        match self {
            CaseError::Io { .. } => None,
            CaseError::Parse { field, .. } | CaseError::Invalid { field, .. } => Some(field),
        }
    }

    /// The location (file, line, column), if any.
    pub fn location(&self) -> Option<&Location> {
        match self {
            CaseError::Io { .. } => None,
            CaseError::Parse { location, .. } | CaseError::Invalid { location, .. } => {
                Some(location)
            }
        }
    }

    /// A validation error of `field` (no location yet: [`crate::ParSimCase::from_ron_str`]
    /// adds it). The value is printed with [`edl_core::limits::format_number`] for numbers.
    pub(crate) fn invalid(field: impl Into<String>, value: impl ValueText, reason: &str) -> Self {
        CaseError::Invalid {
            location: Box::new(Location {
                file: "<case>".to_string(),
                line: None,
                column: None,
            }),
            field: field.into(),
            value: value.value_text(),
            reason: reason.to_string(),
        }
    }
}

/// How a rejected value is printed in a [`CaseError::Invalid`]: numbers with at most 6
/// significant digits (never a 300-digit decimal), text as given.
pub(crate) trait ValueText {
    /// The value as message text.
    fn value_text(&self) -> String;
}

impl ValueText for f64 {
    fn value_text(&self) -> String {
        edl_core::limits::format_number(*self)
    }
}

impl ValueText for &f64 {
    fn value_text(&self) -> String {
        edl_core::limits::format_number(**self)
    }
}

impl ValueText for bool {
    fn value_text(&self) -> String {
        self.to_string()
    }
}

impl ValueText for &str {
    fn value_text(&self) -> String {
        (*self).to_string()
    }
}

impl ValueText for String {
    fn value_text(&self) -> String {
        self.clone()
    }
}

impl ValueText for &String {
    fn value_text(&self) -> String {
        (*self).clone()
    }
}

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
        write!(
            f,
            "t = {:.3} s, altitude {:.1} m, range {:.1} m, speed {:.2} m/s",
            self.time_s, self.altitude_m, self.range_m, self.speed_m_s
        )
    }
}

/// A run that could not finish.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The case failed validation.
    #[error("invalid case: {0}")]
    Case(#[from] CaseError),
    /// No landing before the time limit.
    #[error("no landing before the time limit of {max_time_s} s; state reached: {reached}")]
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
        /// The state at the start of the failing phase.
        reached: StateReached,
    },
    /// The atmosphere model could not be evaluated.
    #[error(
        "atmosphere model failed at altitude {altitude_m:.1} m ({message}); state reached: {reached}"
    )]
    Atmosphere {
        /// The altitude asked for.
        altitude_m: f64,
        /// The model's message.
        message: String,
        /// The state at the start of the failing phase.
        reached: StateReached,
    },
    /// The fill time `n·D0/V` could not be formed because the speed at line stretch is zero.
    #[error("stage `{stage}`: fill time n·D0/V undefined at line stretch (speed {speed_m_s} m/s)")]
    FillTimeUndefined {
        /// Stage name.
        stage: String,
        /// Speed at line stretch.
        speed_m_s: f64,
    },
}
