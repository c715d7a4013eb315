//! A local tangent plane about a point of an ellipsoid: east/north metres ⇄ latitude/longitude,
//! for landing dispersions (statistics in metres about the mean landing point, ellipses drawn
//! back on the map).
//!
//! # Coordinates
//! The plane coordinates of a point are its azimuthal equidistant coordinates about the origin,
//! the same as the launch-site north/east of [`crate::planet`]: with s the length of the
//! geodesic from the origin to the point and α its azimuth at the origin (clockwise from
//! north), east = s sin α, north = s cos α. The forward map is [`crate::planet::geodesic_inverse`]
//! (Vincenty's inverse method on the ellipsoid, the closed-form great circle on a sphere),
//! reused, not duplicated; the inverse map is [`geodesic_direct`] of (α = atan2(east, north),
//! s = √(east² + north²)). Distances from the origin are exact (to the 0.5 mm of Vincenty's
//! methods) in every direction; the map is not conformal away from the origin (a landing
//! cloud of 10 km radius is distorted by a relative (s/R)²/6 ≈ 4e-7 in its shape).
//!
//! # Direct problem
//! [`geodesic_direct`]: the point at distance s along the geodesic leaving `p1` at azimuth α₁,
//! by Vincenty's direct method (T. Vincenty, "Direct and inverse solutions of geodesics on the
//! ellipsoid with application of nested equations", Survey Review 23(176), 1975, eqs. 1–9),
//! with the reduced latitude tan U₁ = (1 − f) tan φ₁, σ₁ = atan2(tan U₁, cos α₁),
//! sin α = cos U₁ sin α₁, u² = cos²α (a² − b²)/b², the series A(u²), B(u²) and the iteration
//! σ = s/(b A) + Δσ(σ) to 1e-13 rad (at most 100 iterations; it converges in a few for any
//! distance, unlike the inverse problem). On a sphere (f = 0) A = 1, B = C = 0 and the same
//! formulas are the closed-form great circle. Longitudes are returned in (−π, π].
//!
//! Round trips inverse → direct are tested at 1 mm (tests below), which checks the two
//! independently written methods against each other.

use crate::geodesy::{Ellipsoid, Geodetic};
use crate::planet::geodesic_inverse;

/// Convergence threshold of the σ iteration of the direct method \[rad\] (6e-7 m on Earth).
const DIRECT_TOLERANCE_RAD: f64 = 1e-13;
/// Iteration cap of the direct method (it converges in a handful).
const DIRECT_MAX_ITERATIONS: usize = 100;

/// An angle wrapped to (−π, π].
fn wrap_pi(a: f64) -> f64 {
    let w = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if w == -std::f64::consts::PI {
        std::f64::consts::PI
    } else {
        w
    }
}

/// The ground point (height 0) at `distance_m` from `p1` along the geodesic of initial azimuth
/// `azimuth_rad` (clockwise from north) on `e`: Vincenty's direct method (module docs).
pub fn geodesic_direct(
    e: &Ellipsoid,
    p1: &Geodetic,
    azimuth_rad: f64,
    distance_m: f64,
) -> Geodetic {
    let a = e.semi_major_axis_m;
    let f = e.flattening;
    let b = a * (1.0 - f);
    let (sa1, ca1) = azimuth_rad.sin_cos();
    let tan_u1 = (1.0 - f) * p1.latitude_rad.tan();
    let cu1 = 1.0 / (1.0 + tan_u1 * tan_u1).sqrt();
    let su1 = tan_u1 * cu1;
    let sigma1 = tan_u1.atan2(ca1);
    let sin_alpha = cu1 * sa1;
    let cos2_alpha = 1.0 - sin_alpha * sin_alpha;
    let u2 = cos2_alpha * (a * a - b * b) / (b * b);
    let big_a = 1.0 + u2 / 16384.0 * (4096.0 + u2 * (-768.0 + u2 * (320.0 - 175.0 * u2)));
    let big_b = u2 / 1024.0 * (256.0 + u2 * (-128.0 + u2 * (74.0 - 47.0 * u2)));
    let sigma0 = distance_m / (b * big_a);
    let mut sigma = sigma0;
    let mut cos_2sm = (2.0 * sigma1 + sigma).cos();
    for _ in 0..DIRECT_MAX_ITERATIONS {
        cos_2sm = (2.0 * sigma1 + sigma).cos();
        let (ss, cs) = sigma.sin_cos();
        let delta = big_b
            * ss
            * (cos_2sm
                + big_b / 4.0
                    * (cs * (-1.0 + 2.0 * cos_2sm * cos_2sm)
                        - big_b / 6.0
                            * cos_2sm
                            * (-3.0 + 4.0 * ss * ss)
                            * (-3.0 + 4.0 * cos_2sm * cos_2sm)));
        let next = sigma0 + delta;
        let done = (next - sigma).abs() < DIRECT_TOLERANCE_RAD;
        sigma = next;
        if done {
            cos_2sm = (2.0 * sigma1 + sigma).cos();
            break;
        }
    }
    let (ss, cs) = sigma.sin_cos();
    let tmp = su1 * ss - cu1 * cs * ca1;
    let lat = (su1 * cs + cu1 * ss * ca1).atan2((1.0 - f) * sin_alpha.hypot(tmp));
    let lambda = (ss * sa1).atan2(cu1 * cs - su1 * ss * ca1);
    let c = f / 16.0 * cos2_alpha * (4.0 + f * (4.0 - 3.0 * cos2_alpha));
    let l = lambda
        - (1.0 - c)
            * f
            * sin_alpha
            * (sigma + c * ss * (cos_2sm + c * cs * (-1.0 + 2.0 * cos_2sm * cos_2sm)));
    Geodetic::new(lat, wrap_pi(p1.longitude_rad + l), 0.0)
}

/// The azimuthal equidistant tangent plane about `origin` on `ellipsoid` (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentPlane {
    /// The origin (its height is ignored).
    pub origin: Geodetic,
    /// The surface the geodesics run on.
    pub ellipsoid: Ellipsoid,
}

impl TangentPlane {
    /// The plane about `origin` on `ellipsoid`.
    pub fn new(ellipsoid: Ellipsoid, origin: Geodetic) -> Self {
        Self { origin, ellipsoid }
    }

    /// (east, north) \[m\] of the ground position of `p`.
    pub fn east_north(&self, p: &Geodetic) -> (f64, f64) {
        let (s, az) = geodesic_inverse(&self.ellipsoid, &self.origin, p);
        let (sa, ca) = az.sin_cos();
        (s * sa, s * ca)
    }

    /// The ground point at (east, north) \[m\] (height 0).
    pub fn geodetic(&self, east_m: f64, north_m: f64) -> Geodetic {
        let s = east_m.hypot(north_m);
        if s == 0.0 {
            return Geodetic::new(self.origin.latitude_rad, self.origin.longitude_rad, 0.0);
        }
        geodesic_direct(&self.ellipsoid, &self.origin, east_m.atan2(north_m), s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direct_inverts_the_inverse_on_wgs84_and_the_sphere() {
        // Vincenty's direct and inverse methods are independent; each is good to 0.5 mm.
        for e in [Ellipsoid::WGS84, Ellipsoid::sphere(6_371_000.0)] {
            for &(lat, lon) in &[(37.097, -6.739), (-60.0, 179.9), (0.0, 0.0), (80.0, 45.0)] {
                let o = Geodetic::from_degrees(lat, lon, 0.0);
                for &s in &[1.0, 1234.5, 50_000.0, 800_000.0, 5_000_000.0] {
                    for k in 0..12 {
                        let az = (k as f64 * 30.0 + 7.0).to_radians();
                        let p = geodesic_direct(&e, &o, az, s);
                        let (s2, az2) = geodesic_inverse(&e, &o, &p);
                        assert!(
                            (s2 - s).abs() < 1e-3,
                            "{e:?} {lat} {lon} s {s} az {az}: {s2}"
                        );
                        let daz = wrap_pi(az2 - az).abs();
                        assert!(
                            daz * s < 1e-3,
                            "{e:?} {lat} {lon} s {s}: azimuth {az2} vs {az}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn sphere_quarter_circle_and_antimeridian() {
        // On a sphere of radius R, R π/2 due north from the equator reaches the pole; R π/2
        // due east along the equator from 135° E reaches −135° (across the antimeridian).
        let e = Ellipsoid::sphere(6_371_000.0);
        let quarter = 6_371_000.0 * std::f64::consts::FRAC_PI_2;
        let p = geodesic_direct(&e, &Geodetic::from_degrees(0.0, 10.0, 0.0), 0.0, quarter);
        assert!((p.latitude_rad.to_degrees() - 90.0).abs() < 1e-9);
        let p = geodesic_direct(
            &e,
            &Geodetic::from_degrees(0.0, 135.0, 0.0),
            std::f64::consts::FRAC_PI_2,
            quarter,
        );
        assert!(p.latitude_rad.abs() < 1e-12);
        assert!((p.longitude_rad.to_degrees() + 135.0).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn plane_round_trip_and_axes() {
        let plane = TangentPlane::new(Ellipsoid::WGS84, Geodetic::from_degrees(37.0, -7.0, 0.0));
        for &(e, n) in &[
            (0.0, 0.0),
            (1000.0, 0.0),
            (0.0, -2500.0),
            (-31_000.0, 47_000.0),
        ] {
            let p = plane.geodetic(e, n);
            let (e2, n2) = plane.east_north(&p);
            assert!(
                (e2 - e).abs() < 1e-3 && (n2 - n).abs() < 1e-3,
                "{e} {n} -> {e2} {n2}"
            );
        }
        // 1 km north: the latitude grows by 1000 m / M(37°) (meridian radius of curvature).
        let p = plane.geodetic(0.0, 1000.0);
        let e2 = Ellipsoid::WGS84.eccentricity_squared();
        let s = 37f64.to_radians().sin();
        let m = Ellipsoid::WGS84.semi_major_axis_m * (1.0 - e2) / (1.0 - e2 * s * s).powf(1.5);
        let dlat = p.latitude_rad - 37f64.to_radians();
        assert!((dlat * m - 1000.0).abs() < 1e-3, "{}", dlat * m);
        assert!((p.longitude_rad - (-7f64).to_radians()).abs() < 1e-15);
    }
}
