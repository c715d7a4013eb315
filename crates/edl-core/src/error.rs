//! The error type of edl-core.
//!
//! One `thiserror` enum, [`CoreError`]; every variant carries the offending value(s) so a
//! message can name what was wrong. Table construction has its own [`TableError`] (the table
//! module's contract), which converts into [`CoreError::Table`].

use crate::table::TableError;

/// Every error edl-core reports.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CoreError {
    /// A coefficient table was rejected (see [`TableError`]).
    #[error(transparent)]
    Table(#[from] TableError),
    /// An ellipsoid with a non-positive or non-finite semi-major axis, or a flattening outside
    /// [0, 1).
    #[error(
        "invalid ellipsoid: semi-major axis {semi_major_axis_m} m must be finite and positive \
         and flattening {flattening} must lie in [0, 1)"
    )]
    InvalidEllipsoid {
        /// The semi-major axis given \[m\].
        semi_major_axis_m: f64,
        /// The flattening given [-].
        flattening: f64,
    },
    /// A gravity model parameter that is non-finite or outside its physical range.
    #[error("invalid gravity model: {parameter} = {value} ({requirement})")]
    InvalidGravityModel {
        /// The parameter's name as it appears in a case file (`mu_m3_s2`, `j2`, `radius_m`).
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// A physical input that is non-finite or outside its range (e.g. a negative nose radius).
    #[error("invalid {quantity} = {value} ({requirement})")]
    InvalidInput {
        /// The quantity's name with its unit (`nose_radius_m`).
        quantity: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
}
