//! [`Warning`]: a legal but suspicious case, reported beside the results.
//!
//! Some cases are legal but almost certainly not what the user meant: stage triggers out of
//! order (a main armed under a drogue that is already below the main's altitude fires together
//! with it), a trigger that is true the moment it is armed, a canopy that never opens before
//! landing, a landing faster than any stage's steady descent. edl runs them, prints each
//! warning, lists them in `summary.json` under `warnings`, and counts them in studies.

use std::fmt;

use serde::{Deserialize, Serialize};

/// One warning: a stable code for scripts, the field it concerns, and a sentence for people.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Warning {
    /// Stable identifier (`trigger_order`, `trigger_true_when_armed`, `canopy_never_opened`,
    /// `landing_faster_than_steady_descent`, ...).
    pub code: String,
    /// Field path the warning concerns (`stages[1].trigger`), empty when none.
    pub field: String,
    /// What is suspicious, with the numbers.
    pub message: String,
}

impl Warning {
    /// A warning with the given code, field path and message.
    pub fn new(code: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        Warning {
            code: code.to_string(),
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Warning {
    /// `warning[code] field: message`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "warning[{}]: {}", self.code, self.message)
        } else {
            write!(f, "warning[{}] {}: {}", self.code, self.field, self.message)
        }
    }
}
