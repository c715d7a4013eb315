//! The study file format (RON).
//!
//! ```ron
//! Study(
//!     name: "Stratos III Monte Carlo",          // optional, for the report
//!     base: File("stratos3_alpha0.ron"),       // relative to the study file; or inline: ParSim(ParSimCase(..))
//!     method: MonteCarlo(
//!         runs: 10000,
//!         seed: 20180930,
//!         dispersions: [
//!             (parameter: "body.mass_kg", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1)),
//!             (parameter: "initial.speed_m_s", mode: Offset, distribution: Normal(std: 5.0)),
//!         ],
//!         correlation: Some((parameters: ["a", "b"], matrix: [[1.0, 0.5], [0.5, 1.0]])),   // optional
//!     ),
//!     // or: method: Grid(axes: [(parameter: "stages[name=main].area_m2", values: Linspace(start: 20.0, end: 40.0, count: 5))]),
//!     constraints: [Envelopes, AtMost(metric: "stages[main].peak_force.force_N", value: 20000.0)],   // optional
//!     objective: Some(Minimize("landing.speed_m_s")),                                                 // optional
//!     key_metrics: ["landing.speed_m_s"],     // optional: the metrics plotted (a default set otherwise)
//! )
//! ```
//!
//! Grid values: `List([..])`; `Linspace(start, end, count)`: `start + k (end − start)/(count − 1)`;
//! `Logspace(start, end, count)`: `start (end/start)^(k/(count − 1))` (start, end > 0, given in
//! the parameter's own units, not as exponents). `count = 1` gives `start`. The grid is the full
//! factorial of the axes, the last axis varying fastest.
//!
//! Dispersion modes and distributions: see [`crate::dist`].
//!
//! Constraints: `Envelopes` (every envelope check of the summary, i.e. every boolean metric,
//! must be true), `AtMost(metric, value)` (metric ≤ value), `AtLeast(metric, value)`
//! (metric ≥ value). A run that failed, or lacks the metric, violates the constraint.

use serde::{Deserialize, Serialize};

use crate::dist::{Distribution, Mode};

/// A study file (written `Study(..)` in RON).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename = "Study", deny_unknown_fields)]
pub struct StudyFile {
    /// A title for the report (default: empty).
    #[serde(default)]
    pub name: String,
    /// The base case.
    pub base: Base,
    /// Grid or Monte Carlo.
    pub method: Method,
    /// Constraints on each run (default: none).
    #[serde(default)]
    pub constraints: Vec<Constraint>,
    /// The objective of a grid search (default: none).
    #[serde(default)]
    pub objective: Option<Objective>,
    /// The metrics to plot (default: landing, peak loads and maxima found in the summary).
    #[serde(default)]
    pub key_metrics: Vec<String>,
}

/// The base case of a study.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Base {
    /// A case file, relative to the study file's directory.
    File(String),
    /// An inline ParSim case (relative file paths in it are relative to the study file).
    ParSim(Box<edl_parsim::ParSimCase>),
    /// An inline TumSim case (relative file paths in it are relative to the study file).
    TumSim(Box<edl_tumsim::TumSimCase>),
}

/// How the runs are generated.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Method {
    /// Full-factorial grid.
    Grid {
        /// The axes (at least one).
        axes: Vec<Axis>,
    },
    /// Monte Carlo sampling.
    MonteCarlo {
        /// Number of dispersed runs (≥ 1); the nominal run comes on top.
        runs: usize,
        /// Master seed: run i's random stream depends only on (seed, i).
        seed: u64,
        /// One per dispersed parameter (at least one).
        dispersions: Vec<Dispersion>,
        /// Correlations among some of the dispersed parameters (default: none).
        #[serde(default)]
        correlation: Option<Correlation>,
    },
}

/// One grid axis.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Parameter path into the case.
    pub parameter: String,
    /// Its values.
    pub values: Values,
}

/// The values of a grid axis.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Values {
    /// Explicit values.
    List(Vec<f64>),
    /// `count` evenly spaced values from `start` to `end` inclusive.
    Linspace {
        /// First value.
        start: f64,
        /// Last value.
        end: f64,
        /// Number of values (≥ 1).
        count: usize,
    },
    /// `count` geometrically spaced values from `start` to `end` inclusive (both > 0).
    Logspace {
        /// First value (> 0).
        start: f64,
        /// Last value (> 0).
        end: f64,
        /// Number of values (≥ 1).
        count: usize,
    },
}

impl Values {
    /// The values, or why there are none.
    pub fn expand(&self) -> Result<Vec<f64>, String> {
        let fraction = |k: usize, count: usize| {
            if count == 1 {
                0.0
            } else {
                k as f64 / (count - 1) as f64
            }
        };
        let values = match *self {
            Values::List(ref v) => v.clone(),
            Values::Linspace { start, end, count } => (0..count)
                .map(|k| {
                    if k + 1 == count && count > 1 {
                        end
                    } else {
                        start + fraction(k, count) * (end - start)
                    }
                })
                .collect(),
            Values::Logspace { start, end, count } => {
                if !(start > 0.0 && end > 0.0) {
                    return Err(format!(
                        "Logspace needs start > 0 and end > 0, got start = {start}, end = {end}"
                    ));
                }
                (0..count)
                    .map(|k| {
                        if k + 1 == count && count > 1 {
                            end
                        } else {
                            start * (end / start).powf(fraction(k, count))
                        }
                    })
                    .collect()
            }
        };
        if values.is_empty() {
            return Err("the axis has no values".to_string());
        }
        if let Some(bad) = values.iter().find(|x| !x.is_finite()) {
            return Err(format!("the axis has the non-finite value {bad}"));
        }
        Ok(values)
    }
}

/// One Monte Carlo dispersion.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dispersion {
    /// Parameter path into the case.
    pub parameter: String,
    /// How the drawn variate becomes the value.
    pub mode: Mode,
    /// The distribution of the variate.
    pub distribution: Distribution,
}

/// A correlation matrix over some dispersed parameters.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Correlation {
    /// The parameters (each one of the dispersions), in matrix order.
    pub parameters: Vec<String>,
    /// The symmetric positive-definite correlation matrix, unit diagonal.
    pub matrix: Vec<Vec<f64>>,
}

/// A constraint on each run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Constraint {
    /// Every envelope check (boolean metric) of the summary passes.
    Envelopes,
    /// metric ≤ value.
    AtMost {
        /// Metric name.
        metric: String,
        /// Upper bound.
        value: f64,
    },
    /// metric ≥ value.
    AtLeast {
        /// Metric name.
        metric: String,
        /// Lower bound.
        value: f64,
    },
}

impl Constraint {
    /// A label for tables: `envelopes`, `metric <= value`, `metric >= value`.
    pub fn label(&self) -> String {
        match self {
            Constraint::Envelopes => "all envelope checks pass".to_string(),
            Constraint::AtMost { metric, value } => format!("{metric} <= {value}"),
            Constraint::AtLeast { metric, value } => format!("{metric} >= {value}"),
        }
    }
}

/// The objective of a grid search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Objective {
    /// Lowest value of the metric among feasible runs.
    Minimize(String),
    /// Highest value of the metric among feasible runs.
    Maximize(String),
}

impl Objective {
    /// The metric.
    pub fn metric(&self) -> &str {
        match self {
            Objective::Minimize(m) | Objective::Maximize(m) => m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing() {
        assert_eq!(
            Values::Linspace {
                start: 1.0,
                end: 2.0,
                count: 3
            }
            .expand()
            .unwrap(),
            [1.0, 1.5, 2.0]
        );
        let l = Values::Logspace {
            start: 1.0,
            end: 100.0,
            count: 3,
        }
        .expand()
        .unwrap();
        assert_eq!(l[0], 1.0);
        assert!((l[1] - 10.0).abs() < 1e-12);
        assert_eq!(l[2], 100.0);
        assert_eq!(
            Values::Linspace {
                start: 5.0,
                end: 7.0,
                count: 1
            }
            .expand()
            .unwrap(),
            [5.0]
        );
        assert!(
            Values::Linspace {
                start: 5.0,
                end: 7.0,
                count: 0
            }
            .expand()
            .is_err()
        );
        assert!(
            Values::Logspace {
                start: 0.0,
                end: 7.0,
                count: 2
            }
            .expand()
            .is_err()
        );
        assert!(Values::List(vec![1.0, f64::NAN]).expand().is_err());
    }
}
