//! The error type of the crate.

use edl_core::limits::{Bounds, format_number};

/// Everything that can go wrong in edl-atmos. Each variant carries the offending value and,
/// for files, the file name and line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AtmosError {
    /// The altitude lies outside the model's range (US76: −5 km to 1000 km) and the policy is
    /// [`crate::OutOfRange::Error`].
    #[error(
        "altitude {altitude_m} m is outside the range of the atmosphere model (US Standard Atmosphere 1976: -5000 m to 1000000 m)"
    )]
    OutOfRange {
        /// The requested geometric altitude \[m\].
        altitude_m: f64,
    },
    /// The altitude lies outside a tabulated atmosphere or wind table and the policy is
    /// [`crate::OutOfRange::Error`].
    #[error("altitude {altitude_m} m is outside the table, which covers {min_m} m to {max_m} m")]
    OutsideTable {
        /// The requested altitude \[m\].
        altitude_m: f64,
        /// Lowest altitude of the table \[m\].
        min_m: f64,
        /// Highest altitude of the table \[m\].
        max_m: f64,
    },
    /// An input that must be finite is NaN or infinite.
    #[error("{quantity} must be finite, got {value}")]
    NotFinite {
        /// Name of the quantity.
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// A model parameter outside its allowed range (for example a negative scale height).
    #[error("invalid {name} = {}: {reason}", format_number(*value))]
    InvalidParameter {
        /// Name of the parameter, as in files.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is required of it, with the allowed range (`must lie in [100, 1e6] m`).
        reason: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A sounding file is malformed or physically impossible.
    #[error("{}", sounding_message(path, *line, reason))]
    InvalidSounding {
        /// The file (or the name given to a string source).
        path: String,
        /// 1-based line number (0 when the problem concerns the file as a whole).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A wind profile is malformed (lengths, ordering, values out of range).
    #[error("invalid wind profile: `{field}` = {value}: {reason}")]
    InvalidWind {
        /// The field of the profile, as in files (`north_m_s[2]`, `altitude_m`).
        field: String,
        /// The offending value as text.
        value: String,
        /// What is wrong, with the allowed range where there is one.
        reason: String,
    },
    /// A model field that is not a number is malformed (an empty sounding path).
    #[error("invalid `{field}` = {value}: {reason}")]
    InvalidField {
        /// The field of the model, as in files (`path`).
        field: String,
        /// The offending value as text.
        value: String,
        /// What is wrong.
        reason: String,
    },
}

impl AtmosError {
    /// [`AtmosError::InvalidParameter`] naming `name` unless `value` lies in `bounds`.
    pub(crate) fn check_parameter(
        name: &'static str,
        value: f64,
        bounds: Bounds,
    ) -> Result<(), AtmosError> {
        bounds
            .check(value)
            .map_err(|reason| AtmosError::InvalidParameter {
                name,
                value,
                reason,
            })
    }

    /// For an invalid model parameter or wind profile: (the field relative to the model or
    /// profile as written in a case file, the value as text, the reason), so that a case file's
    /// validation can name `atmosphere.scale_height_m` or `wind.north_m_s[2]`.
    pub fn parameter(&self) -> Option<(String, String, String)> {
        match self {
            AtmosError::InvalidParameter {
                name,
                value,
                reason,
            } => Some((name.to_string(), format_number(*value), reason.clone())),
            AtmosError::InvalidWind {
                field,
                value,
                reason,
            }
            | AtmosError::InvalidField {
                field,
                value,
                reason,
            } => Some((field.clone(), value.clone(), reason.clone())),
            _ => None,
        }
    }
}

/// `file:line: reason`, or `file: reason` for a problem of the whole file (line 0).
fn sounding_message(path: &str, line: usize, reason: &str) -> String {
    if line > 0 {
        format!("{path}:{line}: {reason}")
    } else {
        format!("{path}: {reason}")
    }
}
