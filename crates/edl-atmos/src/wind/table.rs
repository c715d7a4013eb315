//! The resolved form of every tabulated wind: levels of (north, east) over geometric altitude.
//!
//! Between two levels each component is linear in altitude: the components are interpolated,
//! never the direction, so a wind turning through north between 350° and 10° passes through
//! 0° (and its speed dips to cos 10° of the levels' at the middle), as the vector mean of the
//! two levels. Above the highest level the highest level's wind is held; below the lowest the
//! lowest level's, scaled by the surface layer where there is one ([`super::surface`]).
//! Evaluation is [`edl_core::interpolation`]'s, clamped ([`Extrapolation::Clamp`]), with a
//! binary search over the levels or a search from the previous call's interval: no allocation.

use std::cell::Cell;

use nalgebra::Vector3;

use edl_core::interpolation::{Extrapolation, Segment, segment, segment_near};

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
        self.eval(altitude_m, |z| segment(z, altitude_m, Extrapolation::Clamp))
    }

    /// [`WindTable::wind_ned`], the same value bit for bit, with the level interval found
    /// from `hint` (the interval of the previous call, updated): along a trajectory the next
    /// altitude lies in the same interval or the next one, so no binary search is needed.
    #[inline]
    pub fn wind_ned_near(&self, altitude_m: f64, hint: &Cell<usize>) -> Vector3<f64> {
        self.eval(altitude_m, |z| {
            segment_near(z, altitude_m, Extrapolation::Clamp, hint)
        })
    }

    /// The wind at `altitude_m`, `find` giving its [`Segment`] on the levels, clamped.
    #[inline(always)]
    fn eval(&self, altitude_m: f64, find: impl FnOnce(&[f64]) -> Option<Segment>) -> Vector3<f64> {
        let (n_s, e_s) = (&self.north_m_s, &self.east_m_s);
        let Some(&lowest) = self.altitude_m.first() else {
            return Vector3::zeros();
        };
        if altitude_m < lowest {
            let k = self.surface.factor(altitude_m);
            return Vector3::new(k * n_s[0], k * e_s[0], 0.0);
        }
        match find(&self.altitude_m) {
            Some(s) => Vector3::new(s.value(n_s), s.value(e_s), 0.0),
            None => Vector3::new(n_s[0], e_s[0], 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hinted lookup gives the binary search's value bit for bit, whatever the hint:
    /// walking down and up the table, jumping, on the levels themselves, outside the table.
    #[test]
    fn hinted_lookup_is_the_binary_search() {
        let z = vec![10.0, 250.0, 1_000.0, 1_001.0, 5_000.0, 12_000.0, 30_000.0];
        let n: Vec<f64> = z.iter().map(|h| (h * 1e-3_f64).sin() * 20.0).collect();
        let e: Vec<f64> = z
            .iter()
            .map(|h| (h * 7e-4_f64).cos() * 15.0 - 3.0)
            .collect();
        let t = WindTable::new(
            z.clone(),
            n,
            e,
            SurfaceLayer::PowerLaw {
                exponent: 1.0 / 7.0,
            },
        )
        .with_ground(0.0);
        let hint = Cell::new(0);
        let mut queries: Vec<f64> = (0..=700).map(|k| 31_000.0 - 47.3 * k as f64).collect();
        queries.extend((0..=700).map(|k| -100.0 + 47.3 * k as f64));
        queries.extend(z.iter().copied());
        queries.extend([
            5.0,
            29_999.0,
            11.0,
            12_000.0,
            1_000.5,
            f64::NAN,
            40_000.0,
            250.0,
        ]);
        for q in queries {
            let a = t.wind_ned(q);
            let b = t.wind_ned_near(q, &hint);
            for k in 0..3 {
                assert_eq!(a[k].to_bits(), b[k].to_bits(), "component {k} at {q} m");
            }
        }
        // a stale hint beyond the table (another table's) is clamped
        let stale = Cell::new(99);
        assert_eq!(t.wind_ned_near(2_000.0, &stale), t.wind_ned(2_000.0));
        assert_eq!(stale.get(), 3);
    }
}
