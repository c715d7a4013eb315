//! The work budget of one run ([`RunBudget`]): how many integrator steps and how much wall-clock
//! time a run may take before it fails with a clear message.
//!
//! edl's input contract (DESIGN.md §5) promises that nothing hangs on user input: every run
//! ends, on the ground, at its time limit, or on its budget. A run over budget fails with
//! [`BudgetExceeded`]-style errors of the simulator that name the limit; in a study that run is
//! recorded as failed with its inputs, and the study goes on. The budget is checked between
//! integrator steps, never inside the right-hand side, so that it costs nothing measurable.
//!
//! [`BudgetExceeded`]: RunBudget

use serde::{Deserialize, Serialize};

use crate::limits::Bounds;

/// Default step budget of one run (all phases together).
pub const DEFAULT_MAX_STEPS: u64 = 2_000_000;
/// Default wall-clock budget of one run \[s\].
pub const DEFAULT_MAX_WALL_TIME_S: f64 = 120.0;
/// Allowed range of `budget.max_steps`.
pub const MAX_STEPS_BOUNDS: Bounds = Bounds::closed(1.0, 1e9, "steps");
/// Allowed range of `budget.max_wall_time_s`.
pub const MAX_WALL_TIME_BOUNDS: Bounds = Bounds::closed(1e-3, 86_400.0, "s");

/// Step and wall-clock budget of a run (case field `budget`, all parts optional).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunBudget {
    /// Largest number of accepted plus rejected integrator steps over the whole run
    /// (default 2 000 000; allowed 1 ... 1e9).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    /// Largest wall-clock time of the run \[s\] (default 120; allowed 0.001 ... 86 400).
    #[serde(default = "default_max_wall_time_s")]
    pub max_wall_time_s: f64,
}

fn default_max_steps() -> u64 {
    DEFAULT_MAX_STEPS
}

fn default_max_wall_time_s() -> f64 {
    DEFAULT_MAX_WALL_TIME_S
}

impl Default for RunBudget {
    fn default() -> Self {
        RunBudget {
            max_steps: DEFAULT_MAX_STEPS,
            max_wall_time_s: DEFAULT_MAX_WALL_TIME_S,
        }
    }
}

impl RunBudget {
    /// The first field out of range, as (field name relative to `budget`, value, reason).
    pub fn check(&self) -> Result<(), (&'static str, f64, String)> {
        let steps = self.max_steps as f64;
        MAX_STEPS_BOUNDS
            .check(steps)
            .map_err(|r| ("max_steps", steps, r))?;
        MAX_WALL_TIME_BOUNDS
            .check(self.max_wall_time_s)
            .map_err(|r| ("max_wall_time_s", self.max_wall_time_s, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_budget_is_valid_and_zero_is_not() {
        assert!(RunBudget::default().check().is_ok());
        let b = RunBudget {
            max_steps: 0,
            ..RunBudget::default()
        };
        assert_eq!(b.check().unwrap_err().0, "max_steps");
        let b = RunBudget {
            max_wall_time_s: f64::NAN,
            ..RunBudget::default()
        };
        assert_eq!(b.check().unwrap_err().0, "max_wall_time_s");
    }
}
