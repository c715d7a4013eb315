//! The wind profile of a case file ([`WindProfile`]) and its validation.

use edl_core::limits::{Bounds, format_number};
use serde::{Deserialize, Serialize};

use crate::AtmosError;

/// Allowed range of a wind component \[m/s\] (jet streams reach 100 m/s, Neptune's winds 600).
pub const WIND_SPEED_BOUNDS: Bounds = Bounds::closed(-1e3, 1e3, "m/s");
/// Allowed range of a wind table's altitude \[m\].
pub const WIND_ALTITUDE_BOUNDS: Bounds = Bounds::closed(-2e4, 1e7, "m");

/// Wind over altitude. In case files: `None`, `Constant(north_m_s: 3.0, east_m_s: -2.0)`,
/// `Table(altitude_m: [0.0, 1000.0], north_m_s: [2.0, 8.0], east_m_s: [0.0, 1.5])`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum WindProfile {
    /// No wind. The default.
    #[default]
    None,
    /// The same wind at every altitude.
    Constant {
        /// North component [m/s].
        north_m_s: f64,
        /// East component [m/s].
        east_m_s: f64,
    },
    /// Wind tabulated over geometric altitude; linear in between, end values held outside.
    Table {
        /// Altitudes \[m\], strictly increasing, at least one.
        altitude_m: Vec<f64>,
        /// North components [m/s], one per altitude.
        north_m_s: Vec<f64>,
        /// East components [m/s], one per altitude.
        east_m_s: Vec<f64>,
    },
}

impl WindProfile {
    /// Rejects a wind component outside [`WIND_SPEED_BOUNDS`], an altitude outside
    /// [`WIND_ALTITUDE_BOUNDS`], an empty table, tables of unequal lengths and altitudes that do
    /// not increase strictly (NaN and infinity never lie in a range).
    pub fn validate(&self) -> Result<(), AtmosError> {
        let bad = |field: String, value: String, reason: String| {
            Err(AtmosError::InvalidWind {
                field,
                value,
                reason,
            })
        };
        let in_range = |field: &str, v: f64, bounds: Bounds| {
            bounds.check(v).map_err(|reason| AtmosError::InvalidWind {
                field: field.to_string(),
                value: format_number(v),
                reason,
            })
        };
        match self {
            WindProfile::None => Ok(()),
            WindProfile::Constant {
                north_m_s,
                east_m_s,
            } => {
                in_range("north_m_s", *north_m_s, WIND_SPEED_BOUNDS)?;
                in_range("east_m_s", *east_m_s, WIND_SPEED_BOUNDS)
            }
            WindProfile::Table {
                altitude_m,
                north_m_s,
                east_m_s,
            } => {
                if altitude_m.is_empty() {
                    return bad(
                        "altitude_m".to_string(),
                        "[]".to_string(),
                        "the table has no points".to_string(),
                    );
                }
                for (name, values) in [("north_m_s", north_m_s), ("east_m_s", east_m_s)] {
                    if values.len() != altitude_m.len() {
                        return bad(
                            name.to_string(),
                            format!("{} values", values.len()),
                            format!("needs one value per altitude ({})", altitude_m.len()),
                        );
                    }
                }
                for (name, values, bounds) in [
                    ("altitude_m", altitude_m, WIND_ALTITUDE_BOUNDS),
                    ("north_m_s", north_m_s, WIND_SPEED_BOUNDS),
                    ("east_m_s", east_m_s, WIND_SPEED_BOUNDS),
                ] {
                    for (i, v) in values.iter().enumerate() {
                        in_range(&format!("{name}[{i}]"), *v, bounds)?;
                    }
                }
                if let Some(i) = (1..altitude_m.len()).find(|&i| altitude_m[i] <= altitude_m[i - 1])
                {
                    return bad(
                        format!("altitude_m[{i}]"),
                        format_number(altitude_m[i]),
                        format!(
                            "is not above altitude_m[{}] = {} (altitudes must increase strictly)",
                            i - 1,
                            format_number(altitude_m[i - 1])
                        ),
                    );
                }
                Ok(())
            }
        }
    }
}
