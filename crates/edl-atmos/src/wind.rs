//! Wind profiles: the velocity of the air relative to the ground, over altitude.
//!
//! The wind is horizontal, in local North-East-Down components: (north, east, 0) m/s, the
//! direction the air moves *towards* (a "north wind" of meteorology, blowing from the north,
//! has a negative north component). A tabulated profile is linear in altitude between its
//! points and holds its end values outside them.

use edl_core::limits::{Bounds, format_number};
use nalgebra::Vector3;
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
    /// The wind (north, east, 0) [m/s] at `altitude_m`.
    ///
    /// Never NaN: a table is clamped at its ends, and a NaN altitude gets the value of the
    /// lowest table point. (Call [`WindProfile::validate`] first: an invalid table, which this
    /// function does not check, gives an undefined but finite-or-zero result.)
    pub fn wind_ned(&self, altitude_m: f64) -> Vector3<f64> {
        match self {
            WindProfile::None => Vector3::zeros(),
            WindProfile::Constant {
                north_m_s,
                east_m_s,
            } => Vector3::new(*north_m_s, *east_m_s, 0.0),
            WindProfile::Table {
                altitude_m: z,
                north_m_s,
                east_m_s,
            } => {
                let n = z.len().min(north_m_s.len()).min(east_m_s.len());
                if n == 0 {
                    return Vector3::zeros();
                }
                if n == 1 || altitude_m.is_nan() || altitude_m <= z[0] {
                    return Vector3::new(north_m_s[0], east_m_s[0], 0.0);
                }
                if altitude_m >= z[n - 1] {
                    return Vector3::new(north_m_s[n - 1], east_m_s[n - 1], 0.0);
                }
                let j = z[..n].partition_point(|&a| a <= altitude_m).clamp(1, n - 1) - 1;
                let w = (altitude_m - z[j]) / (z[j + 1] - z[j]);
                Vector3::new(
                    north_m_s[j] + w * (north_m_s[j + 1] - north_m_s[j]),
                    east_m_s[j] + w * (east_m_s[j + 1] - east_m_s[j]),
                    0.0,
                )
            }
        }
    }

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
