//! Wind: the velocity of the air relative to the rotating ground, over altitude.
//!
//! The wind is horizontal, in local North-East-Down components: (north, east, 0) m/s, the
//! direction the air moves *towards* (a "north wind" of meteorology, blowing from the north,
//! has a negative north component).
//!
//! A case file describes the wind with a [`WindProfile`] (field `wind`) and, for studies, a
//! [`WindPerturbation`] (field `wind_perturbation`: a factor on the speed and a rotation of the
//! direction). A simulation resolves both once, before it starts, with [`WindProfile::load`]
//! into a [`LoadedWind`], which reads any file and is then evaluated without file access.
//!
//! The perturbation acts on every level of the profile: (n, e) ↦ k·R(φ)·(n, e), with k the
//! speed factor and R(φ) the rotation by φ = `rotation_deg` clockwise seen from above (from
//! north towards east: a wind blowing towards the north, rotated by +90°, blows towards the
//! east). Scaling and rotating the components commute with the linear interpolation between
//! levels, so the perturbed profile is the profile of the perturbed levels.

mod profile;

use std::path::Path;
use std::sync::Arc;

use edl_core::limits::{Bounds, format_number};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub use profile::{WIND_ALTITUDE_BOUNDS, WIND_SPEED_BOUNDS, WindProfile};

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

/// Wind tabulated over geometric altitude (the resolved form of every tabulated profile):
/// linear in altitude between levels, the end values held outside them.
#[derive(Clone, Debug, PartialEq)]
pub struct WindTable {
    altitude_m: Vec<f64>,
    north_m_s: Vec<f64>,
    east_m_s: Vec<f64>,
}

impl WindTable {
    /// A table from validated levels (altitudes strictly increasing, equal lengths, at least
    /// one level).
    pub(crate) fn new(altitude_m: Vec<f64>, north_m_s: Vec<f64>, east_m_s: Vec<f64>) -> Self {
        debug_assert!(!altitude_m.is_empty());
        debug_assert!(altitude_m.len() == north_m_s.len() && altitude_m.len() == east_m_s.len());
        WindTable {
            altitude_m,
            north_m_s,
            east_m_s,
        }
    }

    /// The levels' altitudes \[m\].
    pub fn altitude_m(&self) -> &[f64] {
        &self.altitude_m
    }

    /// (north, east, 0) at `altitude_m`; a NaN altitude gets the lowest level.
    #[inline]
    pub fn wind_ned(&self, altitude_m: f64) -> Vector3<f64> {
        let z = &self.altitude_m;
        let (n_s, e_s) = (&self.north_m_s, &self.east_m_s);
        let n = z.len();
        if n == 1 || altitude_m.is_nan() || altitude_m <= z[0] {
            return Vector3::new(n_s[0], e_s[0], 0.0);
        }
        if altitude_m >= z[n - 1] {
            return Vector3::new(n_s[n - 1], e_s[n - 1], 0.0);
        }
        let j = z.partition_point(|&a| a <= altitude_m) - 1;
        let w = (altitude_m - z[j]) / (z[j + 1] - z[j]);
        Vector3::new(
            n_s[j] + w * (n_s[j + 1] - n_s[j]),
            e_s[j] + w * (e_s[j + 1] - e_s[j]),
            0.0,
        )
    }
}

/// A wind ready for evaluation: no file access, cheap to clone (a table is shared).
#[derive(Clone, Debug, PartialEq)]
pub enum LoadedWind {
    /// No wind.
    Calm,
    /// The same (north, east, 0) at every altitude.
    Constant(Vector3<f64>),
    /// A table over altitude.
    Table(Arc<WindTable>),
}

impl LoadedWind {
    /// Whether there is no wind at any altitude (lets a simulation skip the wind terms).
    #[inline]
    pub fn is_calm(&self) -> bool {
        matches!(self, LoadedWind::Calm)
    }

    /// The wind over a ground at `ground_altitude_m` (a surface layer, where the profile has
    /// one, is referred to it; a profile without one is unchanged).
    pub fn with_ground(self, ground_altitude_m: f64) -> LoadedWind {
        let _ = ground_altitude_m;
        self
    }

    /// The wind (north, east, 0) \[m/s\] at geometric altitude `altitude_m`; never NaN.
    #[inline]
    pub fn wind_ned(&self, altitude_m: f64) -> Vector3<f64> {
        match self {
            LoadedWind::Calm => Vector3::zeros(),
            LoadedWind::Constant(w) => *w,
            LoadedWind::Table(t) => t.wind_ned(altitude_m),
        }
    }
}

impl WindProfile {
    /// Checks the profile and reads any file it names (relative to `base_dir` when given, else
    /// to the working directory), so that a bad wind is reported before a simulation starts.
    pub fn validate_in(&self, base_dir: Option<&Path>) -> Result<(), AtmosError> {
        self.load(base_dir, &WindPerturbation::default())
            .map(|_| ())
    }

    /// Validates the profile and the perturbation, reads any file (relative to `base_dir`
    /// when given) and returns the perturbed wind ready for evaluation.
    pub fn load(
        &self,
        base_dir: Option<&Path>,
        perturbation: &WindPerturbation,
    ) -> Result<LoadedWind, AtmosError> {
        perturbation.validate()?;
        let _ = base_dir;
        self.validate()?;
        Ok(match self {
            WindProfile::None => LoadedWind::Calm,
            WindProfile::Constant {
                north_m_s,
                east_m_s,
            } => {
                let (n, e) = perturbation.apply(*north_m_s, *east_m_s);
                LoadedWind::Constant(Vector3::new(n, e, 0.0))
            }
            WindProfile::Table {
                altitude_m,
                north_m_s,
                east_m_s,
            } => {
                let (north, east) = north_m_s
                    .iter()
                    .zip(east_m_s)
                    .map(|(n, e)| perturbation.apply(*n, *e))
                    .unzip();
                LoadedWind::Table(Arc::new(WindTable::new(altitude_m.clone(), north, east)))
            }
        })
    }
}
