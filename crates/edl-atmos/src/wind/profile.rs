//! The wind profile of a case file ([`WindProfile`]) and its validation.

use edl_core::limits::{Bounds, format_number};
use serde::{Deserialize, Serialize};

use super::surface::SurfaceLayer;
use crate::AtmosError;
use crate::sounding::SoundingFormat;

/// Allowed range of a wind component \[m/s\] (jet streams reach 100 m/s, Neptune's winds 600).
pub const WIND_SPEED_BOUNDS: Bounds = Bounds::closed(-1e3, 1e3, "m/s");
/// Allowed range of a wind speed (`speed_m_s` of `ConstantFrom`, `TableFrom`) \[m/s\].
pub const WIND_SPEED_MAGNITUDE_BOUNDS: Bounds = Bounds::closed(0.0, 1e3, "m/s");
/// Allowed range of a direction the wind blows from (`from_deg`) \[deg\], clockwise from north.
pub const WIND_DIRECTION_BOUNDS: Bounds = Bounds::below(0.0, 360.0, "deg");
/// Allowed range of a wind table's altitude \[m\].
pub const WIND_ALTITUDE_BOUNDS: Bounds = Bounds::closed(-2e4, 1e7, "m");

/// Wind over altitude (field `wind` of a case file). Spellings:
///
/// ```text
/// wind: None,
/// wind: Constant(north_m_s: 3.0, east_m_s: -2.0),
/// wind: ConstantFrom(speed_m_s: 10.0, from_deg: 270.0),
/// wind: Table(altitude_m: [0.0, 1000.0], north_m_s: [2.0, 8.0], east_m_s: [0.0, 1.5]),
/// wind: TableFrom(altitude_m: [10.0, 5000.0], speed_m_s: [4.0, 20.0], from_deg: [300.0, 270.0],
///                 surface_layer: PowerLaw(exponent: 0.14)),
/// wind: Sounding(path: "soundings/el_arenosillo.txt", format: Uwyo, surface_layer: LogLaw(roughness_length_m: 0.03)),
/// ```
///
/// `surface_layer` (optional, default `None`) and `format` (optional, default `Auto`) may be
/// left out. Conventions in [`crate::wind`]. [`WindProfile::load`] turns a profile into a
/// [`LoadedWind`](crate::LoadedWind) to evaluate:
///
/// ```
/// use edl_atmos::{WindPerturbation, WindProfile};
///
/// // 10 m/s from the west (270°): the air moves east, at every altitude.
/// let westerly = WindProfile::ConstantFrom { speed_m_s: 10.0, from_deg: 270.0 };
/// let wind = westerly.load(None, &WindPerturbation::default())?;
/// let [north, east, down] = wind.wind_ned(5000.0).into();
/// assert!(north.abs() < 1e-12 && (east - 10.0).abs() < 1e-12 && down == 0.0);
///
/// // A table: linear between its levels, the highest level held above.
/// let table: WindProfile = ron::from_str(
///     "Table(altitude_m: [0.0, 1000.0], north_m_s: [2.0, 8.0], east_m_s: [0.0, 1.5])",
/// )?;
/// let wind = table.load(None, &WindPerturbation::default())?;
/// assert!((wind.wind_ned(500.0)[0] - 5.0).abs() < 1e-12);
/// assert!((wind.wind_ned(3000.0)[0] - 8.0).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum WindProfile {
    /// No wind. The default.
    #[default]
    None,
    /// The same wind at every altitude, as components.
    Constant {
        /// North component (where the air moves to) \[m/s\], [−1000, 1000].
        north_m_s: f64,
        /// East component \[m/s\], [−1000, 1000].
        east_m_s: f64,
    },
    /// The same wind at every altitude, meteorological: speed and the direction it blows FROM.
    ConstantFrom {
        /// Speed \[m/s\], [0, 1000].
        speed_m_s: f64,
        /// Direction the wind blows from \[deg\], clockwise from north, [0, 360).
        from_deg: f64,
    },
    /// Wind tabulated over geometric altitude as components; linear in between, the highest
    /// level held above, the lowest below (or the surface layer).
    Table {
        /// Altitudes \[m\], strictly increasing, at least one, [−20 000, 1e7].
        altitude_m: Vec<f64>,
        /// North components \[m/s\], one per altitude, [−1000, 1000].
        north_m_s: Vec<f64>,
        /// East components \[m/s\], one per altitude, [−1000, 1000].
        east_m_s: Vec<f64>,
        /// Below the lowest level (default none).
        #[serde(default)]
        surface_layer: SurfaceLayer,
    },
    /// Wind tabulated over geometric altitude as speed and direction from; each level is
    /// converted to components, which are interpolated (never the angle).
    TableFrom {
        /// Altitudes \[m\], strictly increasing, at least one, [−20 000, 1e7].
        altitude_m: Vec<f64>,
        /// Speeds \[m/s\], one per altitude, [0, 1000].
        speed_m_s: Vec<f64>,
        /// Directions the wind blows from \[deg\], clockwise from north, one per altitude,
        /// [0, 360).
        from_deg: Vec<f64>,
        /// Below the lowest level (default none).
        #[serde(default)]
        surface_layer: SurfaceLayer,
    },
    /// The wind levels of a sounding file ([`crate::sounding`]).
    Sounding {
        /// The file; a relative path is relative to the case file's folder.
        path: String,
        /// `Uwyo`, `Csv` or `Auto` (default: from the name and content).
        #[serde(default)]
        format: SoundingFormat,
        /// Below the lowest level (default none).
        #[serde(default)]
        surface_layer: SurfaceLayer,
    },
}

fn invalid(field: String, value: String, reason: String) -> AtmosError {
    AtmosError::InvalidWind {
        field,
        value,
        reason,
    }
}

fn in_range(field: &str, v: f64, bounds: Bounds) -> Result<(), AtmosError> {
    bounds
        .check(v)
        .map_err(|reason| invalid(field.to_string(), format_number(v), reason))
}

/// Checks a table: at least one level, every other column as long as `altitude_m`, every value
/// in its range (`name[i]`), altitudes strictly increasing.
fn check_table(altitude_m: &[f64], columns: [(&str, &[f64], Bounds); 2]) -> Result<(), AtmosError> {
    if altitude_m.is_empty() {
        return Err(invalid(
            "altitude_m".to_string(),
            "[]".to_string(),
            "the table has no levels (at least one is needed)".to_string(),
        ));
    }
    for (name, values, _) in &columns {
        if values.len() != altitude_m.len() {
            return Err(invalid(
                name.to_string(),
                format!("{} values", values.len()),
                format!("needs one value per altitude ({})", altitude_m.len()),
            ));
        }
    }
    for (i, v) in altitude_m.iter().enumerate() {
        in_range(&format!("altitude_m[{i}]"), *v, WIND_ALTITUDE_BOUNDS)?;
    }
    for (name, values, bounds) in &columns {
        for (i, v) in values.iter().enumerate() {
            in_range(&format!("{name}[{i}]"), *v, *bounds)?;
        }
    }
    if let Some(i) = (1..altitude_m.len()).find(|&i| altitude_m[i] <= altitude_m[i - 1]) {
        return Err(invalid(
            format!("altitude_m[{i}]"),
            format_number(altitude_m[i]),
            format!(
                "is not above altitude_m[{}] = {} (altitudes must increase strictly)",
                i - 1,
                format_number(altitude_m[i - 1])
            ),
        ));
    }
    Ok(())
}

impl WindProfile {
    /// Checks the fields without reading any file: components in [`WIND_SPEED_BOUNDS`], speeds
    /// in [`WIND_SPEED_MAGNITUDE_BOUNDS`], directions in [`WIND_DIRECTION_BOUNDS`], altitudes in
    /// [`WIND_ALTITUDE_BOUNDS`] and strictly increasing, tables non-empty and of equal lengths,
    /// the surface layer's parameter in range, a sounding's path not empty. Each error is an
    /// [`AtmosError::InvalidWind`] naming the field relative to the profile (`speed_m_s[2]`,
    /// `from_deg[0]`, `surface_layer.exponent`, `path`) with the value and the allowed range.
    pub fn validate(&self) -> Result<(), AtmosError> {
        match self {
            WindProfile::None => Ok(()),
            WindProfile::Constant {
                north_m_s,
                east_m_s,
            } => {
                in_range("north_m_s", *north_m_s, WIND_SPEED_BOUNDS)?;
                in_range("east_m_s", *east_m_s, WIND_SPEED_BOUNDS)
            }
            WindProfile::ConstantFrom {
                speed_m_s,
                from_deg,
            } => {
                in_range("speed_m_s", *speed_m_s, WIND_SPEED_MAGNITUDE_BOUNDS)?;
                in_range("from_deg", *from_deg, WIND_DIRECTION_BOUNDS)
            }
            WindProfile::Table {
                altitude_m,
                north_m_s,
                east_m_s,
                surface_layer,
            } => {
                check_table(
                    altitude_m,
                    [
                        ("north_m_s", north_m_s, WIND_SPEED_BOUNDS),
                        ("east_m_s", east_m_s, WIND_SPEED_BOUNDS),
                    ],
                )?;
                surface_layer.validate()
            }
            WindProfile::TableFrom {
                altitude_m,
                speed_m_s,
                from_deg,
                surface_layer,
            } => {
                check_table(
                    altitude_m,
                    [
                        ("speed_m_s", speed_m_s, WIND_SPEED_MAGNITUDE_BOUNDS),
                        ("from_deg", from_deg, WIND_DIRECTION_BOUNDS),
                    ],
                )?;
                surface_layer.validate()
            }
            WindProfile::Sounding {
                path,
                surface_layer,
                ..
            } => {
                if path.trim().is_empty() {
                    return Err(invalid(
                        "path".to_string(),
                        format!("{path:?}"),
                        "is empty (the sounding file to read)".to_string(),
                    ));
                }
                surface_layer.validate()
            }
        }
    }

    /// The sounding file this profile reads, if any.
    pub fn sounding_path(&self) -> Option<&str> {
        match self {
            WindProfile::Sounding { path, .. } => Some(path),
            _ => None,
        }
    }
}
