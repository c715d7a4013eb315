//! [`LoadedWind`]: a wind ready for evaluation (no file access, cheap to clone).

use std::cell::Cell;
use std::sync::Arc;

use nalgebra::Vector3;

use super::table::WindTable;

/// A wind ready for evaluation: no file access, cheap to clone (a table is shared).
#[derive(Clone, Debug, PartialEq)]
pub enum LoadedWind {
    /// No wind.
    Calm,
    /// The same (north, east, 0) at every altitude.
    Constant(Vector3<f64>),
    /// A table over altitude (from `Table`, `TableFrom` or `Sounding`).
    Table(Arc<WindTable>),
}

impl LoadedWind {
    /// Whether there is no wind at any altitude (lets a simulation skip the wind terms).
    #[inline]
    pub fn is_calm(&self) -> bool {
        matches!(self, LoadedWind::Calm)
    }

    /// The wind over a ground at `ground_altitude_m` \[m\]: a surface layer, where the profile
    /// has one, is referred to it ([`super::surface`]); a profile without one is unchanged.
    /// Simulators call it once, after [`crate::WindProfile::load`], with the case's ground.
    pub fn with_ground(self, ground_altitude_m: f64) -> LoadedWind {
        match self {
            LoadedWind::Table(t) => {
                let moved = t.with_ground(ground_altitude_m);
                if moved == *t {
                    LoadedWind::Table(t)
                } else {
                    LoadedWind::Table(Arc::new(moved))
                }
            }
            other => other,
        }
    }

    /// The wind (north, east, 0) \[m/s\] at geometric altitude `altitude_m`, where the air
    /// moves to; never NaN.
    #[inline]
    pub fn wind_ned(&self, altitude_m: f64) -> Vector3<f64> {
        match self {
            LoadedWind::Calm => Vector3::zeros(),
            LoadedWind::Constant(w) => *w,
            LoadedWind::Table(t) => t.wind_ned(altitude_m),
        }
    }

    /// [`LoadedWind::wind_ned`], the same value, with a table's interval search started
    /// from `hint` ([`WindTable::wind_ned_near`]; one `Cell` per trajectory).
    #[inline]
    pub fn wind_ned_near(&self, altitude_m: f64, hint: &Cell<usize>) -> Vector3<f64> {
        match self {
            LoadedWind::Calm => Vector3::zeros(),
            LoadedWind::Constant(w) => *w,
            LoadedWind::Table(t) => t.wind_ned_near(altitude_m, hint),
        }
    }

    /// The table behind a tabulated wind (for reporting), `None` for a calm or constant wind.
    pub fn table(&self) -> Option<&WindTable> {
        match self {
            LoadedWind::Table(t) => Some(t),
            _ => None,
        }
    }
}
