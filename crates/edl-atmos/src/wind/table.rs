//! The resolved form of every tabulated wind: levels of (north, east) over geometric altitude.
//!
//! Between two levels each component is linear in altitude: the components are interpolated,
//! never the direction, so a wind turning through north between 350° and 10° passes through
//! 0° (and its speed dips to cos 10° of the levels' at the middle), as the vector mean of the
//! two levels. Above the highest level the highest level's wind is held; below the lowest the
//! lowest level's, scaled by the surface layer where there is one ([`super::surface`]).
//! Evaluation is a binary search over the levels: no allocation.

use nalgebra::Vector3;

use super::surface::{ResolvedSurface, SurfaceLayer};

/// Wind tabulated over geometric altitude.
#[derive(Clone, Debug, PartialEq)]
pub struct WindTable {
    altitude_m: Vec<f64>,
    north_m_s: Vec<f64>,
    east_m_s: Vec<f64>,
    layer: SurfaceLayer,
    surface: ResolvedSurface,
}

impl WindTable {
    /// A table from validated levels (altitudes strictly increasing, equal lengths, at least
    /// one level), its surface layer referred to a ground at altitude 0 until
    /// [`WindTable::with_ground`].
    pub(crate) fn new(
        altitude_m: Vec<f64>,
        north_m_s: Vec<f64>,
        east_m_s: Vec<f64>,
        layer: SurfaceLayer,
    ) -> Self {
        debug_assert!(!altitude_m.is_empty());
        debug_assert!(altitude_m.len() == north_m_s.len() && altitude_m.len() == east_m_s.len());
        let lowest = altitude_m.first().copied().unwrap_or(0.0);
        WindTable {
            surface: layer.resolve(0.0, lowest),
            altitude_m,
            north_m_s,
            east_m_s,
            layer,
        }
    }

    /// The same table with its surface layer referred to a ground at `ground_altitude_m`.
    pub(crate) fn with_ground(&self, ground_altitude_m: f64) -> WindTable {
        let lowest = self.altitude_m.first().copied().unwrap_or(0.0);
        WindTable {
            surface: self.layer.resolve(ground_altitude_m, lowest),
            ..self.clone()
        }
    }

    /// Whether the surface layer changes the wind (a layer given and the lowest level above the
    /// ground).
    pub fn has_surface_layer(&self) -> bool {
        self.surface != ResolvedSurface::Off
    }

    /// The levels' altitudes \[m\].
    pub fn altitude_m(&self) -> &[f64] {
        &self.altitude_m
    }

    /// The levels' north components \[m/s\].
    pub fn north_m_s(&self) -> &[f64] {
        &self.north_m_s
    }

    /// The levels' east components \[m/s\].
    pub fn east_m_s(&self) -> &[f64] {
        &self.east_m_s
    }

    /// (north, east, 0) at `altitude_m`; a NaN altitude gets the lowest level's wind.
    #[inline]
    pub fn wind_ned(&self, altitude_m: f64) -> Vector3<f64> {
        let z = &self.altitude_m;
        let (n_s, e_s) = (&self.north_m_s, &self.east_m_s);
        let n = z.len();
        if n == 0 {
            return Vector3::zeros();
        }
        if altitude_m.is_nan() {
            return Vector3::new(n_s[0], e_s[0], 0.0);
        }
        if altitude_m <= z[0] {
            let k = if altitude_m < z[0] {
                self.surface.factor(altitude_m)
            } else {
                1.0
            };
            return Vector3::new(k * n_s[0], k * e_s[0], 0.0);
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
