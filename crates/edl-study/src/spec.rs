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
//!             (parameter: "wind_perturbation.speed_factor", mode: Absolute,
//!              distribution: TruncatedNormal(mean: 1.0, std: 0.2, low: 0.4, high: 1.6)),
//!             (parameter: "wind.Sounding.path", mode: Absolute,       // a string: one file per run
//!              distribution: Choice(values: ["soundings/a.txt", "soundings/b.txt"])),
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
//! Size budget (checked by `edl check` and `edl study` alike, before anything is allocated):
//! a grid has at most [`MAX_GRID_POINTS`] points (the product of the axis sizes, computed with
//! checked arithmetic; each `count` at most that too), a Monte Carlo at most [`MAX_RUNS`] runs.
//! Axis values must be finite, and so must the spacing: `Linspace` needs `end − start` finite,
//! `Logspace` needs `end / start` finite and non-zero.
//!
//! Dispersion modes and distributions: see [`crate::dist`]. A `Choice(values: [..])` draws
//! one element of a list of numbers or of strings (mode `Absolute` only, not in a
//! correlation); a list of strings disperses a string field, such as the sounding file of
//! `wind: Sounding(path: ..)`, its relative paths meaning what they mean in the base case
//! (relative to the base case file's folder). Every distinct string is checked once, with its
//! files, when the study is loaded (by `edl check` as by `edl study`). In the outputs a string
//! parameter's column holds the drawn string; it is left out of the sensitivity fit and the
//! scatter plots (it has no order) and summary.md gives instead the runs and the mean of the
//! key metrics for each of its values.
//!
//! Plots of a study (see [`crate::plots`]): histograms and input scatter plots of the key
//! metrics, the landing-range distribution, and, when the runs report `landing.east_m` and
//! `landing.north_m` (3-D ParSim), the landing points at equal scales (`landing_points.svg`)
//! and the landing map (`landing_map.svg`, [`crate::landing_map`]). summary.md and `edl study`
//! then also give the landing spread and dispersion ([`crate::output::landing_spread`]).
//!
//! Constraints: `Envelopes` (every envelope check of the summary, i.e. every boolean metric,
//! must be true), `AtMost(metric, value)` (metric ≤ value), `AtLeast(metric, value)`
//! (metric ≥ value), `InRecoveryZone` (the landing point lies in `landing.recovery_zone`),
//! `OutsideKeepOutZones` (it lies in none of `landing.keep_out`). A run that failed, or lacks
//! the metric (or the landing point), violates the constraint.
//!
//! Landing dispersion (see [`crate::landing`], [`crate::dispersion`], [`crate::zones`]):
//!
//! ```ron
//!     landing: Some((
//!         probabilities: [0.5, 0.95, 0.99],          // containment ellipses (default)
//!         color_by: Some("landing.speed_m_s"),       // the landing map's colour (default)
//!         recovery_zone: Some((name: "recovery area", shape: Circle(latitude_deg: 36.6, longitude_deg: -7.4, radius_m: 20000.0))),
//!         keep_out: [(name: "coast", shape: GeoJson(path: "zones/coast.geojson"))],
//!     )),
//! ```

use serde::{Deserialize, Serialize};

use crate::dist::{Distribution, Mode};

/// Most grid points of one study (the product of the axis sizes).
pub const MAX_GRID_POINTS: usize = 1_000_000;
/// Most dispersed runs of one Monte Carlo study.
pub const MAX_RUNS: usize = 1_000_000;

/// Why a grid axis has no values: the sub-field at fault (`count`, `start`, `end`, or empty
/// for the axis as a whole) and the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct ValuesError {
    /// The field inside `values` (`count`, `start`, `end`), or empty.
    pub field: &'static str,
    /// What is wrong, with the value and the allowed range.
    pub message: String,
}

fn values_error(field: &'static str, message: String) -> ValuesError {
    ValuesError { field, message }
}

/// A study file (written `Study(..)` in RON). [`crate::load::parse_study_text`] reads one
/// (unknown fields refused, with their place); [`crate::load::load_study`] also loads its base
/// case and checks every parameter path against it.
///
/// ```
/// use edl_study::StudyError;
/// use edl_study::load::parse_study_text;
/// use edl_study::spec::{Base, Method};
///
/// let study = parse_study_text(
///     r#"Study(
///         base: File("stratos3_alpha0.ron"),
///         method: MonteCarlo(runs: 500, seed: 7, dispersions: [
///             (parameter: "body.mass_kg", mode: Relative,
///              distribution: Uniform(low: -0.1, high: 0.1)),
///         ]),
///     )"#,
///     "mass.ron",
/// )?;
/// assert!(matches!(&study.base, Base::File(f) if f == "stratos3_alpha0.ron"));
/// assert!(matches!(
///     &study.method,
///     Method::MonteCarlo { runs: 500, seed: 7, dispersions, .. } if dispersions.len() == 1
/// ));
/// assert!(study.constraints.is_empty() && study.objective.is_none()); // optional fields
///
/// // A misspelt field: refused, with its line and column.
/// let typo = parse_study_text("Study(base: File(\"a.ron\"), methd: Grid(axes: []))", "t.ron");
/// assert!(matches!(typo, Err(StudyError::Parse { line: 1, .. })), "{typo:?}");
/// # Ok::<(), StudyError>(())
/// ```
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
    /// Landing dispersion options: containment probabilities, the map's colour metric,
    /// recovery and keep-out zones (default: none; the dispersion of a study whose runs report
    /// a landing point is computed either way).
    #[serde(default)]
    pub landing: Option<Landing>,
}

/// Most containment probabilities of `landing.probabilities`.
pub const MAX_PROBABILITIES: usize = 8;
/// The range of each containment probability.
pub const PROBABILITY_BOUNDS: edl_core::limits::Bounds =
    edl_core::limits::Bounds::closed(0.01, 0.9999, "");

fn default_probabilities() -> Vec<f64> {
    crate::dispersion::DEFAULT_PROBABILITIES.to_vec()
}

/// Landing dispersion options of a study (see [`crate::landing`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Landing {
    /// Containment probabilities of the ellipses besides 1σ, 2σ, 3σ (default 0.5, 0.95, 0.99;
    /// at most [`MAX_PROBABILITIES`], each in [0.01, 0.9999]).
    #[serde(default = "default_probabilities")]
    pub probabilities: Vec<f64>,
    /// The metric colouring the points of the landing map (default `landing.speed_m_s`).
    #[serde(default)]
    pub color_by: Option<String>,
    /// The recovery zone: P(landing outside) is reported.
    #[serde(default)]
    pub recovery_zone: Option<crate::zones::ZoneSpec>,
    /// Keep-out zones: P(landing inside) of each is reported.
    #[serde(default)]
    pub keep_out: Vec<crate::zones::ZoneSpec>,
}

/// The base case of a study.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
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
#[non_exhaustive]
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
#[non_exhaustive]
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
    /// The number of values, checked against the budget and the finiteness of the spacing
    /// before anything is allocated.
    pub fn count(&self) -> Result<usize, ValuesError> {
        use edl_core::limits::format_number as f;
        let (start, end, count) = match *self {
            Values::List(ref v) => {
                if v.is_empty() {
                    return Err(values_error("", "the list of values is empty".into()));
                }
                if let Some((k, bad)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                    return Err(values_error(
                        "",
                        format!("value {k} is {}, not a finite number", f(*bad)),
                    ));
                }
                return Ok(v.len());
            }
            Values::Linspace { start, end, count } | Values::Logspace { start, end, count } => {
                (start, end, count)
            }
        };
        if count == 0 || count > MAX_GRID_POINTS {
            return Err(values_error(
                "count",
                format!("{count} must lie in [1, {}]", f(MAX_GRID_POINTS as f64)),
            ));
        }
        for (name, x) in [("start", start), ("end", end)] {
            if !x.is_finite() {
                return Err(values_error(
                    name,
                    format!("{} is not a finite number", f(x)),
                ));
            }
        }
        if let Values::Logspace { .. } = self {
            if !(start > 0.0 && end > 0.0) {
                return Err(values_error(
                    if start > 0.0 { "end" } else { "start" },
                    format!(
                        "Logspace needs start > 0 and end > 0, got start = {}, end = {}",
                        f(start),
                        f(end)
                    ),
                ));
            }
            let ratio = end / start;
            if !(ratio.is_finite() && ratio > 0.0) {
                return Err(values_error(
                    "end",
                    format!(
                        "the ratio end / start = {} / {} is not a finite positive number",
                        f(end),
                        f(start)
                    ),
                ));
            }
        } else if !(end - start).is_finite() {
            return Err(values_error(
                "end",
                format!(
                    "the span end − start = {} − ({}) overflows",
                    f(end),
                    f(start)
                ),
            ));
        }
        Ok(count)
    }

    /// The values, or why there are none ([`Values::count`] first, so nothing is allocated
    /// beyond the budget).
    pub fn expand(&self) -> Result<Vec<f64>, ValuesError> {
        let count = self.count()?;
        let fraction = |k: usize| {
            if count == 1 {
                0.0
            } else {
                k as f64 / (count - 1) as f64
            }
        };
        let last = |k: usize| k + 1 == count && count > 1;
        let values: Vec<f64> = match *self {
            Values::List(ref v) => v.clone(),
            Values::Linspace { start, end, .. } => (0..count)
                .map(|k| {
                    if last(k) {
                        end
                    } else {
                        start + fraction(k) * (end - start)
                    }
                })
                .collect(),
            Values::Logspace { start, end, .. } => (0..count)
                .map(|k| {
                    if last(k) {
                        end
                    } else {
                        start * (end / start).powf(fraction(k))
                    }
                })
                .collect(),
        };
        // With finite ends and a finite span every value is finite; keep the guarantee local.
        if let Some(bad) = values.iter().find(|x| !x.is_finite()) {
            return Err(values_error(
                "",
                format!(
                    "the axis has the non-finite value {}",
                    edl_core::limits::format_number(*bad)
                ),
            ));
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
#[non_exhaustive]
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
    /// The run lands inside `landing.recovery_zone`.
    InRecoveryZone,
    /// The run lands outside every zone of `landing.keep_out`.
    OutsideKeepOutZones,
}

impl Constraint {
    /// A label for tables: `envelopes`, `metric <= value`, `metric >= value`.
    pub fn label(&self) -> String {
        match self {
            Constraint::Envelopes => "all envelope checks pass".to_string(),
            Constraint::AtMost { metric, value } => {
                format!("{metric} <= {}", edl_core::limits::format_number(*value))
            }
            Constraint::AtLeast { metric, value } => {
                format!("{metric} >= {}", edl_core::limits::format_number(*value))
            }
            Constraint::InRecoveryZone => "lands in the recovery zone".to_string(),
            Constraint::OutsideKeepOutZones => "lands outside every keep-out zone".to_string(),
        }
    }
}

/// The objective of a grid search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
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
        // Sizes are checked before anything is allocated.
        for count in [usize::MAX, 10_000_000_000, MAX_GRID_POINTS + 1] {
            let e = Values::Linspace {
                start: 1.0,
                end: 2.0,
                count,
            }
            .count()
            .unwrap_err();
            assert_eq!(e.field, "count");
            assert!(e.message.contains("[1, 1e6]"), "{}", e.message);
        }
        let e = Values::Linspace {
            start: f64::INFINITY,
            end: 2.0,
            count: 3,
        }
        .expand()
        .unwrap_err();
        assert_eq!(
            (e.field, e.message.as_str()),
            ("start", "inf is not a finite number")
        );
        let e = Values::Linspace {
            start: -1e308,
            end: 1e308,
            count: 3,
        }
        .expand()
        .unwrap_err();
        assert_eq!(e.field, "end");
        assert!(
            Values::Logspace {
                start: 1e-300,
                end: 1e300,
                count: 3
            }
            .expand()
            .is_err()
        );
    }
}
