//! JSON without silent nulls.
//!
//! serde_json writes a non-finite `f64` (NaN, ±inf) as `null`, silently. edl's outputs never
//! hold a non-finite number (DESIGN.md §5), so every JSON output goes through
//! [`to_value`] / [`to_string_pretty`] here: they first look for a non-finite number with
//! [`edl_core::finite::first_non_finite`] (the walker the simulators check their summaries
//! with) and fail naming its path (`stages[0].peak_force.force_N`; entries of a map by their
//! index), and only then hand the value to serde_json.

use std::fmt;

use edl_core::finite::first_non_finite;
use edl_core::limits::format_number;
use serde::Serialize;

/// A non-finite number met before serializing (or a serializer error), with its path.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFinite(pub String);

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NonFinite {}

/// An error naming the path of the first non-finite number of `value`, if it holds one.
pub fn check<T: Serialize + ?Sized>(value: &T) -> Result<(), NonFinite> {
    match first_non_finite(value) {
        None => Ok(()),
        Some((path, v)) => {
            let key = if path.is_empty() {
                "(the value)"
            } else {
                &path
            };
            Err(NonFinite(format!(
                "`{key}` is {}: a non-finite number cannot be written to JSON",
                format_number(v)
            )))
        }
    }
}

/// `value` as a JSON value; an error naming the path of the first non-finite number.
pub fn to_value<T: Serialize + ?Sized>(value: &T) -> Result<serde_json::Value, NonFinite> {
    check(value)?;
    serde_json::to_value(value).map_err(|e| NonFinite(e.to_string()))
}

/// `value` as pretty JSON text ending in a newline; an error naming the path of the first
/// non-finite number.
pub fn to_string_pretty<T: Serialize + ?Sized>(value: &T) -> Result<String, NonFinite> {
    check(value)?;
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| NonFinite(e.to_string()))
}

/// Why an output streamed into a file (runs.csv, landing.geojson) could not be written.
#[derive(Debug)]
pub enum WriteError {
    /// A value would be a non-finite number (the message names where).
    NotFinite(String),
    /// The file could not be written.
    Io(std::io::Error),
}

impl WriteError {
    /// The study error of writing `path`.
    pub fn at(self, path: &std::path::Path) -> crate::error::StudyError {
        match self {
            WriteError::NotFinite(m) => {
                crate::error::StudyError::non_finite(Some(path.to_path_buf()), None, m)
            }
            WriteError::Io(e) => crate::error::StudyError::io(path, e),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Serialize;

    use super::*;

    #[derive(Serialize)]
    struct Peak {
        force_n: f64,
    }

    #[derive(Serialize)]
    struct Stage {
        name: String,
        peak: Option<Peak>,
    }

    #[derive(Serialize)]
    enum Trigger {
        Altitude { altitude_m: f64 },
    }

    #[derive(Serialize)]
    struct Summary {
        speed: f64,
        stages: Vec<Stage>,
        trigger: Trigger,
        extra: BTreeMap<String, f32>,
    }

    fn summary() -> Summary {
        Summary {
            speed: 13.6,
            stages: vec![
                Stage {
                    name: "drogue".into(),
                    peak: None,
                },
                Stage {
                    name: "main".into(),
                    peak: Some(Peak { force_n: 3900.0 }),
                },
            ],
            trigger: Trigger::Altitude { altitude_m: 800.0 },
            extra: BTreeMap::from([("a".to_string(), 1.0)]),
        }
    }

    #[test]
    fn finite_values_pass_unchanged() {
        let s = summary();
        assert_eq!(to_value(&s).ok(), serde_json::to_value(&s).ok());
        let text = to_string_pretty(&s).unwrap_or_default();
        assert!(text.ends_with("}\n") && text.contains("3900.0"), "{text}");
    }

    #[test]
    fn non_finite_values_name_their_key() {
        let mut s = summary();
        if let Some(p) = s.stages[1].peak.as_mut() {
            p.force_n = f64::INFINITY;
        }
        assert_eq!(
            to_value(&s).unwrap_err().0,
            "`stages[1].peak.force_n` is inf: a non-finite number cannot be written to JSON"
        );
        let mut s = summary();
        s.trigger = Trigger::Altitude {
            altitude_m: f64::NAN,
        };
        assert!(
            to_string_pretty(&s)
                .unwrap_err()
                .0
                .starts_with("`trigger.Altitude.altitude_m` is NaN")
        );
        let mut s = summary();
        s.extra.insert("b".into(), f32::NEG_INFINITY);
        assert!(
            to_value(&s)
                .unwrap_err()
                .0
                .starts_with("`extra[1]` is -inf")
        );
        assert!(
            to_value(&f64::NAN)
                .unwrap_err()
                .0
                .starts_with("`(the value)`")
        );
    }
}
