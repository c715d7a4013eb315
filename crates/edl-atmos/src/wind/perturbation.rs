//! The perturbation of a wind profile for studies: a factor on the speed and a rotation of the
//! direction, applied to every level.
//!
//! (n, e) ↦ k·R(φ)·(n, e), with k = `speed_factor` and R(φ) the rotation by φ = `rotation_deg`
//! clockwise seen from above (from north towards east: a wind blowing towards the north,
//! rotated by +90°, blows towards the east; a wind *from* 270° rotated by +90° comes from 0°).
//! Scaling and rotating the components commute with the linear interpolation between levels,
//! so the perturbed profile is the profile of the perturbed levels. A surface layer scales the
//! perturbed lowest level.

use edl_core::limits::{Bounds, format_number};
use serde::{Deserialize, Serialize};

use crate::AtmosError;

/// Allowed range of [`WindPerturbation::speed_factor`].
pub const SPEED_FACTOR_BOUNDS: Bounds = Bounds::closed(0.0, 100.0, "");
/// Allowed range of [`WindPerturbation::rotation_deg`] \[deg\].
pub const ROTATION_BOUNDS: Bounds = Bounds::closed(-360.0, 360.0, "deg");

/// A change applied to every level of a wind profile (Monte Carlo dispersions of the wind).
/// In case files: `wind_perturbation: (speed_factor: 1.2, rotation_deg: -15.0)`; both default
/// to no change.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindPerturbation {
    /// Factor on the wind speed, [0, 100] (default 1).
    #[serde(default = "one")]
    pub speed_factor: f64,
    /// Rotation of the wind direction, clockwise seen from above \[deg\], [−360, 360]
    /// (default 0).
    #[serde(default)]
    pub rotation_deg: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for WindPerturbation {
    fn default() -> Self {
        WindPerturbation {
            speed_factor: 1.0,
            rotation_deg: 0.0,
        }
    }
}

impl WindPerturbation {
    /// Whether this perturbation changes nothing.
    pub fn is_identity(&self) -> bool {
        self.speed_factor == 1.0 && self.rotation_deg == 0.0
    }

    /// Rejects a factor or rotation outside its range ([`SPEED_FACTOR_BOUNDS`],
    /// [`ROTATION_BOUNDS`]) as [`AtmosError::InvalidWind`] naming the field.
    pub fn validate(&self) -> Result<(), AtmosError> {
        for (field, value, bounds) in [
            ("speed_factor", self.speed_factor, SPEED_FACTOR_BOUNDS),
            ("rotation_deg", self.rotation_deg, ROTATION_BOUNDS),
        ] {
            bounds
                .check(value)
                .map_err(|reason| AtmosError::InvalidWind {
                    field: field.to_string(),
                    value: format_number(value),
                    reason,
                })?;
        }
        Ok(())
    }

    /// The perturbed (north, east) components.
    #[inline]
    pub fn apply(&self, north: f64, east: f64) -> (f64, f64) {
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        let k = self.speed_factor;
        // clockwise from north towards east: north' = c n − s e, east' = s n + c e
        (k * (c * north - s * east), k * (s * north + c * east))
    }
}
