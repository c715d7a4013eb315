//! The surface layer: how the wind falls to zero between the ground and a profile's lowest
//! level.
//!
//! A measured profile starts some metres above the ground (a radiosonde's first level is the
//! station, a table's first level what its author chose) and holds its lowest value below it.
//! A surface layer instead scales the lowest level's wind by a law of the height above the
//! ground, keeping its direction. With z the height above the ground (altitude − ground
//! altitude) and z_ref the lowest level's height above the ground:
//!
//! - **`PowerLaw(exponent: α)`**: u(z) = u_ref·(z/z_ref)^α for 0 < z < z_ref, 0 at and below the
//!   ground. The empirical wind-profile power law (Hellmann); α ≈ 1/7 ≈ 0.14 over open,
//!   level terrain in neutral air (Peterson & Hennessey, J. Appl. Meteor. 17, 1978), ≈ 0.10
//!   over open water, 0.2-0.4 over forests and towns. Allowed α: [0, 1] (0: the lowest value
//!   down to the ground).
//! - **`LogLaw(roughness_length_m: z0)`**: u(z) = u_ref·ln(z/z0)/ln(z_ref/z0) for
//!   z0 < z < z_ref, 0 for z ≤ z0. The logarithmic profile of the neutral atmospheric surface
//!   layer (Prandtl; e.g. Stull, *An Introduction to Boundary Layer Meteorology*, 1988,
//!   §9.7; displacement height zero). Typical z0 (Wieringa 1992; WMO-No. 8): 0.0002 m open sea,
//!   0.03 m open flat grassland, 0.1-0.25 m farmland, 1-2 m forest and town centres. Allowed
//!   z0: [1e-5, 10] m.
//!
//! Above the lowest level the profile is unchanged. **The layer does nothing** (the lowest value
//! is held below the lowest level, as without a layer) when the lowest level is at or below
//! the ground (z_ref ≤ 0), and for the log law also when z_ref ≤ z0 (the law has no positive
//! value there). The ground is the one given by [`crate::LoadedWind::with_ground`]
//! (the simulators pass the case's ground altitude); before that call it is altitude 0.
//! Both laws are continuous at z_ref (factor 1) and at the ground (factor 0).

use edl_core::limits::{Bounds, format_number};
use serde::{Deserialize, Serialize};

use crate::AtmosError;

/// Allowed range of `PowerLaw(exponent:)`.
pub const POWER_LAW_EXPONENT_BOUNDS: Bounds = Bounds::closed(0.0, 1.0, "");
/// Allowed range of `LogLaw(roughness_length_m:)` \[m\].
pub const ROUGHNESS_LENGTH_BOUNDS: Bounds = Bounds::closed(1e-5, 10.0, "m");

/// The surface layer of a tabulated wind profile. In case files: `surface_layer: None` (the
/// default), `surface_layer: PowerLaw(exponent: 0.14)`,
/// `surface_layer: LogLaw(roughness_length_m: 0.03)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum SurfaceLayer {
    /// The lowest level's wind held down to the ground. The default.
    #[default]
    None,
    /// u(z) = u_ref·(z/z_ref)^α.
    PowerLaw {
        /// α, [0, 1]; 1/7 over open terrain.
        exponent: f64,
    },
    /// u(z) = u_ref·ln(z/z0)/ln(z_ref/z0).
    LogLaw {
        /// z0 \[m\], [1e-5, 10]; 0.03 over grassland.
        roughness_length_m: f64,
    },
}

impl SurfaceLayer {
    /// Rejects a parameter outside its range as [`AtmosError::InvalidWind`] naming
    /// `surface_layer.exponent` or `surface_layer.roughness_length_m`.
    pub fn validate(&self) -> Result<(), AtmosError> {
        let (field, value, bounds) = match *self {
            SurfaceLayer::None => return Ok(()),
            SurfaceLayer::PowerLaw { exponent } => (
                "surface_layer.exponent",
                exponent,
                POWER_LAW_EXPONENT_BOUNDS,
            ),
            SurfaceLayer::LogLaw { roughness_length_m } => (
                "surface_layer.roughness_length_m",
                roughness_length_m,
                ROUGHNESS_LENGTH_BOUNDS,
            ),
        };
        bounds
            .check(value)
            .map_err(|reason| AtmosError::InvalidWind {
                field: field.to_string(),
                value: format_number(value),
                reason,
            })
    }

    /// The layer over a ground at `ground_m` below a lowest level at `lowest_m`, ready for
    /// evaluation.
    pub(crate) fn resolve(&self, ground_m: f64, lowest_m: f64) -> ResolvedSurface {
        let z_ref = lowest_m - ground_m;
        if z_ref.is_nan() || z_ref <= 0.0 {
            return ResolvedSurface::Off;
        }
        match *self {
            SurfaceLayer::None => ResolvedSurface::Off,
            SurfaceLayer::PowerLaw { exponent } => ResolvedSurface::Power {
                ground_m,
                inv_z_ref: 1.0 / z_ref,
                exponent,
            },
            SurfaceLayer::LogLaw { roughness_length_m } => {
                let denominator = (z_ref / roughness_length_m).ln();
                if denominator > 0.0 {
                    ResolvedSurface::Log {
                        ground_m,
                        z0: roughness_length_m,
                        inv_denominator: 1.0 / denominator,
                    }
                } else {
                    ResolvedSurface::Off
                }
            }
        }
    }
}

/// A surface layer referred to its ground, with the constants of its law precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum ResolvedSurface {
    /// No layer.
    Off,
    /// Power law: factor (z/z_ref)^α.
    Power {
        ground_m: f64,
        inv_z_ref: f64,
        exponent: f64,
    },
    /// Log law: factor ln(z/z0)/ln(z_ref/z0).
    Log {
        ground_m: f64,
        z0: f64,
        inv_denominator: f64,
    },
}

impl ResolvedSurface {
    /// The factor on the lowest level's wind at `altitude_m` (below the lowest level), in
    /// [0, 1].
    #[inline]
    pub(crate) fn factor(&self, altitude_m: f64) -> f64 {
        match *self {
            ResolvedSurface::Off => 1.0,
            ResolvedSurface::Power {
                ground_m,
                inv_z_ref,
                exponent,
            } => {
                let z = altitude_m - ground_m;
                if z > 0.0 {
                    (z * inv_z_ref).powf(exponent).min(1.0)
                } else {
                    0.0
                }
            }
            ResolvedSurface::Log {
                ground_m,
                z0,
                inv_denominator,
            } => {
                let z = altitude_m - ground_m;
                if z > z0 {
                    ((z / z0).ln() * inv_denominator).min(1.0)
                } else {
                    0.0
                }
            }
        }
    }
}
