//! The Earth of a point-mass (or rigid-body) simulation in one place: where an inertial
//! position is over the planet, the local frame there, gravity, the initial state from
//! geographic coordinates, and where a point lies as seen from a launch site.
//!
//! # Frames
//! The simulation integrates in an inertial frame, "ECI", that coincides with the planet-fixed
//! frame ("ECEF", z along the rotation axis, x through longitude 0) at t = 0; the planet turns
//! about +z at ω, so `r_ecef = R₃(ω t) r_eci` ([`crate::geodesy::eci_to_ecef`]). Every model
//! here is symmetric about z (the sphere, the ellipsoid, point-mass, J2 and WGS-84 normal
//! gravity), so the height, the latitude, gravity and the local North/East/Up directions of a
//! point follow from its ECI position alone, with no rotation: only its longitude needs t.
//! That keeps the right-hand side free of rotation matrices.
//!
//! The flat model ([`Planet::Flat`]) is not rotating; its "inertial" frame is East-North-Up
//! (x east, y north, z up) with the origin on the ground at the launch site. Latitude and
//! longitude come from the equirectangular mapping about the origin (φ₀, λ₀) on a sphere of
//! radius R_map = 6 371 km (as TumSim's flat Earth): φ = φ₀ + y/R_map,
//! λ = λ₀ + x/(R_map cos φ₀).
//!
//! # Height and latitude
//! On a sphere (no rotation matrices, no iteration): h = |r| − R, φ = atan2(z, √(x² + y²)).
//! On an ellipsoid: [`fast_geodetic`], one Bowring step on normalised vectors (B. R. Bowring,
//! "Transformation from spatial to geographical coordinates", Survey Review 23(181), 1976): no
//! trigonometric function; the latitude is good to 1e-9 rad from −10 km to 1000 km and the
//! height, stationary in the latitude, to better than 1e-8 m (tests against
//! [`crate::geodesy::Ellipsoid::ecef_to_geodetic`]). This is the method of TumSim's
//! `fast_geodetic`, moved here as the shared version.
//!
//! # Local frame and velocity
//! At geodetic latitude φ and (inertial) longitude λ: up û = (cos φ cos λ, cos φ sin λ, sin φ),
//! east ê = (−sin λ, cos λ, 0), north n̂ = (−sin φ cos λ, −sin φ sin λ, cos φ) (the NED frame of
//! [`crate::geodesy`], down = −û). On the polar axis λ is taken as 0. The Earth-relative
//! velocity in inertial axes is v − ω ẑ × r; its NED components are its projections on n̂, ê, −û.
//!
//! # Initial state
//! From latitude, longitude, height, speed V, flight-path angle γ (above the local horizontal)
//! and heading ψ (azimuth clockwise from north) of the velocity *relative to the rotating
//! planet*, at t = 0: r = position of (φ, λ, h) ([`crate::geodesy::Ellipsoid::geodetic_to_ecef`]),
//! v_ned = V (cos γ cos ψ, cos γ sin ψ, −sin γ), v = C_ecef_ned v_ned + ω ẑ × r.
//!
//! # Distance and bearing from a launch site
//! North and east of a point from the launch site are its azimuthal equidistant coordinates
//! about the site: with s the length of the geodesic from the site to the point's ground
//! position (its latitude and longitude) and α its azimuth at the site (clockwise from north,
//! [0°, 360°)), north = s cos α, east = s sin α.
//! - Sphere of radius R: s = R σ with the central angle σ = atan2(|u₁ × u₂|, u₁ · u₂) (u the
//!   unit position vectors: accurate at every distance, unlike the arc cosine), and the initial
//!   azimuth of the great circle α = atan2(sin Δλ cos φ₂, cos φ₁ sin φ₂ − sin φ₁ cos φ₂ cos Δλ).
//! - Ellipsoid: the geodesic by Vincenty's inverse method (T. Vincenty, "Direct and inverse
//!   solutions of geodesics on the ellipsoid with application of nested equations", Survey
//!   Review 23(176), 1975), accurate to 0.5 mm at any distance where it converges (the
//!   iteration on the auxiliary longitude is capped at 200 steps; it fails only for nearly
//!   antipodal points, more than about 19 900 km apart, where the spherical formula on the
//!   sphere of the site's mean radius of curvature √(M N) is used instead). Chosen over the
//!   spherical formulas on a mean sphere, whose scale is off by up to e²/2 ≈ 0.3 % in one
//!   direction (100 m over 30 km), and over a geodesic library (one more dependency).
//! - Flat: the mapping's own plane coordinates, north = R_map (φ − φ₀), east =
//!   R_map cos φ₀ (λ − λ₀), relative to the site.
//!
//! # Downrange
//! [`Downrange`]: the distance from the launch site along the great circle through the release
//! point in the direction of the initial heading: the angle θ of the (planet-fixed) position
//! projected onto the plane of that great circle (spanned by the release position and the
//! horizontal heading direction there), unwrapped over revolutions, times the radius (the
//! sphere's, or the mean radius of curvature √(M N) at the release point on the ellipsoid),
//! measured from the site's own angle. On the flat planet: the horizontal position along the
//! initial heading.

use nalgebra::{Matrix3, Vector3};

use crate::geodesy::{Ellipsoid, Geodetic, eci_to_ecef, wrap_to_pi_inclusive};
use crate::gravity::{Gravitation, GravityModel, point_mass_acceleration};

/// Radius of the equirectangular latitude/longitude mapping of the flat planet \[m\].
pub const FLAT_MAPPING_RADIUS_M: f64 = 6_371_000.0;

/// Iteration cap of Vincenty's inverse method.
const VINCENTY_MAX_ITERATIONS: usize = 200;
/// Convergence threshold of Vincenty's auxiliary longitude \[rad\] (about 6e-6 mm).
const VINCENTY_TOLERANCE_RAD: f64 = 1e-12;

/// The planet of a simulation (all models symmetric about z; see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Planet {
    /// A sphere with point-mass gravity μ/r², turning at `omega_rad_s` (0: the paper's
    /// non-rotating Earth).
    Sphere {
        /// Radius R \[m\].
        radius_m: f64,
        /// Gravitational parameter μ \[m³/s²\].
        mu_m3_s2: f64,
        /// Rotation rate ω \[rad/s\].
        omega_rad_s: f64,
    },
    /// An ellipsoid (WGS-84, say) turning at `omega_rad_s`, with a gravity model.
    Ellipsoid {
        /// The reference ellipsoid (heights are above it, along its normal).
        ellipsoid: Ellipsoid,
        /// Rotation rate ω \[rad/s\].
        omega_rad_s: f64,
        /// Gravitation (evaluated at the inertial position: every model is symmetric about z).
        gravity: GravityModel,
    },
    /// Flat ground, constant gravity, no rotation; the frame is East-North-Up at the origin.
    Flat {
        /// Gravity \[m/s²\] (along −z).
        gravity_m_s2: f64,
        /// Latitude φ₀ of the origin \[rad\].
        origin_latitude_rad: f64,
        /// Longitude λ₀ of the origin \[rad\].
        origin_longitude_rad: f64,
    },
}

/// Height, latitude and the local frame of a point, in inertial axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local {
    /// Height above the reference surface \[m\].
    pub height_m: f64,
    /// Unit vector up (outward normal).
    pub up: Vector3<f64>,
    /// Unit vector north.
    pub north: Vector3<f64>,
    /// Unit vector east.
    pub east: Vector3<f64>,
}

impl Local {
    /// The horizontal (north, east) components of a vector given in inertial axes.
    #[inline]
    pub fn north_east(&self, v: &Vector3<f64>) -> (f64, f64) {
        (v.dot(&self.north), v.dot(&self.east))
    }

    /// A horizontal vector (north, east) in inertial axes.
    #[inline]
    pub fn horizontal(&self, north: f64, east: f64) -> Vector3<f64> {
        self.north * north + self.east * east
    }
}

/// Height and the sines and cosines of latitude and longitude of an ECEF position (or an ECI
/// one, giving the inertial longitude), without trigonometric functions (module
/// documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FastGeodetic {
    /// Height above the ellipsoid \[m\].
    pub height_m: f64,
    /// sin φ.
    pub sin_lat: f64,
    /// cos φ.
    pub cos_lat: f64,
    /// sin λ (0 on the polar axis).
    pub sin_lon: f64,
    /// cos λ (1 on the polar axis).
    pub cos_lon: f64,
}

impl FastGeodetic {
    /// C_ecef_ned: the matrix whose columns are north, east and down in the axes of the input
    /// position (maps NED components to those axes).
    #[inline]
    pub fn c_ecef_ned(&self) -> Matrix3<f64> {
        let (sl, cl, so, co) = (self.sin_lat, self.cos_lat, self.sin_lon, self.cos_lon);
        Matrix3::new(
            -sl * co,
            -so,
            -cl * co, //
            -sl * so,
            co,
            -cl * so, //
            cl,
            0.0,
            -sl,
        )
    }

    /// The local frame (up, north, east) at this point, in the axes of the input position.
    #[inline]
    pub fn local(&self) -> Local {
        let (sl, cl, so, co) = (self.sin_lat, self.cos_lat, self.sin_lon, self.cos_lon);
        Local {
            height_m: self.height_m,
            up: Vector3::new(cl * co, cl * so, sl),
            north: Vector3::new(-sl * co, -sl * so, cl),
            east: Vector3::new(-so, co, 0.0),
        }
    }
}

/// Geodetic height, latitude and longitude (as sines and cosines) of a position: exact and
/// closed form on a sphere (f = 0) and on the polar axis, one Bowring step otherwise (module
/// documentation).
#[inline]
pub fn fast_geodetic(e: &Ellipsoid, r: &Vector3<f64>) -> FastGeodetic {
    let a = e.semi_major_axis_m;
    let f = e.flattening;
    let p = (r.x * r.x + r.y * r.y).sqrt();
    // each normalisation by one division and two products (the hot path of the right-hand
    // side: a division costs several products)
    let (sin_lon, cos_lon) = if p > 0.0 {
        let inv_p = 1.0 / p;
        (r.y * inv_p, r.x * inv_p)
    } else {
        (0.0, 1.0)
    };
    if f == 0.0 || p == 0.0 {
        let rn = (p * p + r.z * r.z).sqrt();
        let (sin_lat, cos_lat) = if rn > 0.0 {
            (r.z / rn, p / rn)
        } else {
            (0.0, 1.0)
        };
        let height_m = if p == 0.0 && f != 0.0 {
            r.z.abs() - a * (1.0 - f)
        } else {
            rn - a
        };
        return FastGeodetic {
            height_m,
            sin_lat,
            cos_lat,
            sin_lon,
            cos_lon,
        };
    }
    let e2 = f * (2.0 - f);
    let b = a * (1.0 - f);
    let ep2 = e2 / (1.0 - e2);
    // Parametric latitude β from tan β = z / ((1 − f) p), then one Bowring update.
    let (cb, sb) = ((1.0 - f) * p, r.z);
    let inv_n = 1.0 / (cb * cb + sb * sb).sqrt();
    let (cb, sb) = (cb * inv_n, sb * inv_n);
    let num = r.z + ep2 * b * sb * sb * sb;
    let den = p - e2 * a * cb * cb * cb;
    let inv_m = 1.0 / (num * num + den * den).sqrt();
    let (sin_lat, cos_lat) = (num * inv_m, den * inv_m);
    let height_m = p * cos_lat + r.z * sin_lat - a * (1.0 - e2 * sin_lat * sin_lat).sqrt();
    FastGeodetic {
        height_m,
        sin_lat,
        cos_lat,
        sin_lon,
        cos_lon,
    }
}

impl Planet {
    /// Rotation rate ω \[rad/s\] (0 for the flat planet).
    #[inline]
    pub fn omega_rad_s(&self) -> f64 {
        match *self {
            Planet::Sphere { omega_rad_s, .. } | Planet::Ellipsoid { omega_rad_s, .. } => {
                omega_rad_s
            }
            Planet::Flat { .. } => 0.0,
        }
    }

    /// The reference surface as an ellipsoid (a sphere of flattening 0); `None` when flat.
    pub fn surface(&self) -> Option<Ellipsoid> {
        match *self {
            Planet::Sphere { radius_m, .. } => Some(Ellipsoid::sphere(radius_m)),
            Planet::Ellipsoid { ellipsoid, .. } => Some(ellipsoid),
            Planet::Flat { .. } => None,
        }
    }

    /// Height above the reference surface \[m\] of an inertial position (the hot path: closed
    /// form on the sphere and the flat planet, [`fast_geodetic`] on the ellipsoid).
    #[inline]
    pub fn height(&self, r: &Vector3<f64>) -> f64 {
        match *self {
            Planet::Sphere { radius_m, .. } => r.norm() - radius_m,
            Planet::Ellipsoid { ellipsoid, .. } => fast_geodetic(&ellipsoid, r).height_m,
            Planet::Flat { .. } => r.z,
        }
    }

    /// Height and the local frame (inertial axes) of an inertial position.
    #[inline]
    pub fn local(&self, r: &Vector3<f64>) -> Local {
        match *self {
            Planet::Sphere { radius_m, .. } => {
                fast_geodetic(&Ellipsoid::sphere(radius_m), r).local()
            }
            Planet::Ellipsoid { ellipsoid, .. } => fast_geodetic(&ellipsoid, r).local(),
            Planet::Flat { .. } => Local {
                height_m: r.z,
                up: Vector3::z(),
                north: Vector3::y(),
                east: Vector3::x(),
            },
        }
    }

    /// Gravitational acceleration \[m/s²\] at an inertial position, inertial axes (no
    /// centrifugal term: the frame is inertial).
    #[inline]
    pub fn gravity(&self, r: &Vector3<f64>) -> Vector3<f64> {
        match *self {
            Planet::Sphere { mu_m3_s2, .. } => point_mass_acceleration(mu_m3_s2, r),
            Planet::Ellipsoid { gravity, .. } => gravity.acceleration(r),
            Planet::Flat { gravity_m_s2, .. } => Vector3::new(0.0, 0.0, -gravity_m_s2),
        }
    }

    /// Velocity relative to the rotating planet, inertial axes: v − ω ẑ × r.
    #[inline]
    pub fn earth_relative_velocity(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let w = self.omega_rad_s();
        if w == 0.0 {
            *v
        } else {
            Vector3::new(v.x + w * r.y, v.y - w * r.x, v.z)
        }
    }

    /// Geodetic latitude, longitude (planet-fixed, (−π, π]) and height of an inertial position
    /// at time `t_s` (ECI = ECEF at t = 0), from edl-core's converged routine (for outputs; the
    /// right-hand side needs only [`Planet::height`] and [`Planet::local`]).
    pub fn geodetic(&self, t_s: f64, r: &Vector3<f64>) -> Geodetic {
        match *self {
            Planet::Sphere { .. } | Planet::Ellipsoid { .. } => {
                // The converged routine (outputs, not the right-hand side): exact on the
                // sphere, 0.1 mm on the ellipsoid at any flight height.
                let e = self.surface().unwrap_or_default();
                let g = e.ecef_to_geodetic(r);
                let lon = wrap_angle(g.longitude_rad - self.omega_rad_s() * t_s);
                Geodetic::new(g.latitude_rad, lon, g.height_m)
            }
            Planet::Flat {
                origin_latitude_rad: lat0,
                origin_longitude_rad: lon0,
                ..
            } => Geodetic::new(
                lat0 + r.y / FLAT_MAPPING_RADIUS_M,
                lon0 + r.x / (FLAT_MAPPING_RADIUS_M * lat0.cos()),
                r.z,
            ),
        }
    }

    /// The inertial position at t = 0 (= ECEF) of a geodetic point.
    pub fn position(&self, p: &Geodetic) -> Vector3<f64> {
        match *self {
            Planet::Sphere { .. } | Planet::Ellipsoid { .. } => {
                self.surface().unwrap_or_default().geodetic_to_ecef(p)
            }
            Planet::Flat {
                origin_latitude_rad: lat0,
                origin_longitude_rad: lon0,
                ..
            } => Vector3::new(
                (p.longitude_rad - lon0) * FLAT_MAPPING_RADIUS_M * lat0.cos(),
                (p.latitude_rad - lat0) * FLAT_MAPPING_RADIUS_M,
                p.height_m,
            ),
        }
    }

    /// The local frame at a geodetic point at t = 0 (inertial = planet-fixed axes).
    fn local_at(&self, p: &Geodetic) -> Local {
        match self {
            Planet::Flat { .. } => self.local(&self.position(p)),
            _ => {
                let (sl, cl) = p.latitude_rad.sin_cos();
                let (so, co) = p.longitude_rad.sin_cos();
                FastGeodetic {
                    height_m: p.height_m,
                    sin_lat: sl,
                    cos_lat: cl,
                    sin_lon: so,
                    cos_lon: co,
                }
                .local()
            }
        }
    }

    /// The horizontal unit vector of azimuth `heading_rad` (clockwise from north) at a
    /// geodetic point, at t = 0.
    pub fn horizontal_direction(&self, p: &Geodetic, heading_rad: f64) -> Vector3<f64> {
        let (s, c) = heading_rad.sin_cos();
        self.local_at(p).horizontal(c, s)
    }

    /// The inertial state (position, velocity) at t = 0 of a point at `p` moving at
    /// `speed_m_s` with flight-path angle `flight_path_angle_rad` (above the horizontal) and
    /// heading `heading_rad` (azimuth clockwise from north) *relative to the rotating planet*.
    pub fn initial_state(
        &self,
        p: &Geodetic,
        speed_m_s: f64,
        flight_path_angle_rad: f64,
        heading_rad: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let r = self.position(p);
        let l = self.local_at(p);
        let (sg, cg) = flight_path_angle_rad.sin_cos();
        let (sh, ch) = heading_rad.sin_cos();
        let v_rel =
            l.horizontal(speed_m_s * cg * ch, speed_m_s * cg * sh) + l.up * (speed_m_s * sg);
        let w = self.omega_rad_s();
        let v = Vector3::new(v_rel.x - w * r.y, v_rel.y + w * r.x, v_rel.z);
        (r, v)
    }

    /// Distance \[m\] of the geodesic from `site` to the ground position of `p` (their latitudes
    /// and longitudes; heights ignored) and its azimuth at the site \[rad\], clockwise from
    /// north in [0, 2π) (0 for coincident points). See the module documentation.
    pub fn distance_bearing(&self, site: &Geodetic, p: &Geodetic) -> (f64, f64) {
        match self.surface() {
            Some(e) => geodesic_inverse(&e, site, p),
            None => {
                let d = self.position(p) - self.position(site);
                let s = d.x.hypot(d.y);
                let az = if s == 0.0 { 0.0 } else { d.x.atan2(d.y) };
                (s, wrap_2pi(az))
            }
        }
    }

    /// (north, east) \[m\] of the ground position of `p` from `site`: azimuthal equidistant
    /// coordinates about the site, s (cos α, sin α) with (s, α) = [`Planet::distance_bearing`].
    pub fn north_east(&self, site: &Geodetic, p: &Geodetic) -> (f64, f64) {
        if self.surface().is_none() {
            let d = self.position(p) - self.position(site);
            return (d.y, d.x);
        }
        let (s, az) = self.distance_bearing(site, p);
        let (sa, ca) = az.sin_cos();
        (s * ca, s * sa)
    }
}

/// An angle wrapped to (−π, π].
fn wrap_angle(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    wrap_to_pi_inclusive(a - tau * (a / tau).round())
}

/// An angle wrapped to [0, 2π).
fn wrap_2pi(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let w = a.rem_euclid(tau);
    if w >= tau { 0.0 } else { w }
}

/// Mean radius of curvature √(M N) of an ellipsoid at a geodetic latitude \[m\] (the radius of
/// a sphere for a flattening of 0).
pub fn mean_radius_of_curvature(e: &Ellipsoid, latitude_rad: f64) -> f64 {
    let e2 = e.eccentricity_squared();
    let s = latitude_rad.sin();
    let w2 = 1.0 - e2 * s * s;
    let n = e.semi_major_axis_m / w2.sqrt();
    let m = e.semi_major_axis_m * (1.0 - e2) / (w2 * w2.sqrt());
    (m * n).sqrt()
}

/// Great-circle distance R σ and initial azimuth on a sphere of radius `radius_m` (closed form,
/// module documentation).
fn sphere_inverse(radius_m: f64, p1: &Geodetic, p2: &Geodetic) -> (f64, f64) {
    let (s1, c1) = p1.latitude_rad.sin_cos();
    let (s2, c2) = p2.latitude_rad.sin_cos();
    let (sd, cd) = (p2.longitude_rad - p1.longitude_rad).sin_cos();
    let u1 = Vector3::new(c1, 0.0, s1);
    let u2 = Vector3::new(c2 * cd, c2 * sd, s2);
    let sigma = u1.cross(&u2).norm().atan2(u1.dot(&u2));
    let y = sd * c2;
    let x = c1 * s2 - s1 * c2 * cd;
    let az = if y == 0.0 && x == 0.0 {
        0.0
    } else {
        y.atan2(x)
    };
    (radius_m * sigma, wrap_2pi(az))
}

/// Length \[m\] and initial azimuth \[rad, [0, 2π)\] of the geodesic from `p1` to `p2` on the
/// ellipsoid `e` (heights ignored): closed form on a sphere, Vincenty's inverse method
/// otherwise (module documentation, with its fallback for nearly antipodal points).
pub fn geodesic_inverse(e: &Ellipsoid, p1: &Geodetic, p2: &Geodetic) -> (f64, f64) {
    let f = e.flattening;
    if f == 0.0 {
        return sphere_inverse(e.semi_major_axis_m, p1, p2);
    }
    let a = e.semi_major_axis_m;
    let b = a * (1.0 - f);
    let l = p2.longitude_rad - p1.longitude_rad;
    let u1 = ((1.0 - f) * p1.latitude_rad.tan()).atan();
    let u2 = ((1.0 - f) * p2.latitude_rad.tan()).atan();
    let (su1, cu1) = u1.sin_cos();
    let (su2, cu2) = u2.sin_cos();
    let mut lambda = l;
    for _ in 0..VINCENTY_MAX_ITERATIONS {
        let (sl, cl) = lambda.sin_cos();
        let y = cu2 * sl;
        let x = cu1 * su2 - su1 * cu2 * cl;
        let sin_sigma = y.hypot(x);
        if sin_sigma == 0.0 {
            // coincident points (or exactly antipodal on the sphere of the iteration)
            let cos_sigma = su1 * su2 + cu1 * cu2 * cl;
            if cos_sigma > 0.0 {
                return (0.0, 0.0);
            }
            break;
        }
        let cos_sigma = su1 * su2 + cu1 * cu2 * cl;
        let sigma = sin_sigma.atan2(cos_sigma);
        let sin_alpha = cu1 * cu2 * sl / sin_sigma;
        let cos2_alpha = 1.0 - sin_alpha * sin_alpha;
        let cos_2sm = if cos2_alpha == 0.0 {
            0.0
        } else {
            cos_sigma - 2.0 * su1 * su2 / cos2_alpha
        };
        let c = f / 16.0 * cos2_alpha * (4.0 + f * (4.0 - 3.0 * cos2_alpha));
        let previous = lambda;
        lambda = l
            + (1.0 - c)
                * f
                * sin_alpha
                * (sigma
                    + c * sin_sigma * (cos_2sm + c * cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)));
        if (lambda - previous).abs() < VINCENTY_TOLERANCE_RAD {
            let (sl, cl) = lambda.sin_cos();
            let y = cu2 * sl;
            let x = cu1 * su2 - su1 * cu2 * cl;
            let sin_sigma = y.hypot(x);
            let cos_sigma = su1 * su2 + cu1 * cu2 * cl;
            let sigma = sin_sigma.atan2(cos_sigma);
            let u2_ = cos2_alpha * (a * a - b * b) / (b * b);
            let big_a =
                1.0 + u2_ / 16384.0 * (4096.0 + u2_ * (-768.0 + u2_ * (320.0 - 175.0 * u2_)));
            let big_b = u2_ / 1024.0 * (256.0 + u2_ * (-128.0 + u2_ * (74.0 - 47.0 * u2_)));
            let d_sigma = big_b
                * sin_sigma
                * (cos_2sm
                    + big_b / 4.0
                        * (cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)
                            - big_b / 6.0
                                * cos_2sm
                                * (-3.0 + 4.0 * sin_sigma * sin_sigma)
                                * (-3.0 + 4.0 * cos_2sm * cos_2sm)));
            let s = b * big_a * (sigma - d_sigma);
            let az = if y == 0.0 && x == 0.0 {
                0.0
            } else {
                y.atan2(x)
            };
            return (s, wrap_2pi(az));
        }
    }
    sphere_inverse(mean_radius_of_curvature(e, p1.latitude_rad), p1, p2)
}

/// The downrange distance along the great circle of the initial heading (module
/// documentation): built once at the release, evaluated per point with an unwrapping
/// reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Downrange {
    /// In-plane unit vectors (planet-fixed): towards the release point, and along the heading.
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    /// Radius of the angle-to-distance conversion \[m\] (0: flat).
    radius_m: f64,
    /// The launch site's downrange (angle, or distance when flat).
    origin: f64,
    omega_rad_s: f64,
}

impl Downrange {
    /// The in-plane basis (towards the release point's ground position, along the heading)
    /// and the radius of the great circle (0 when flat).
    fn plane(
        planet: &Planet,
        release: &Geodetic,
        heading_rad: f64,
    ) -> (Vector3<f64>, Vector3<f64>, f64) {
        let h = planet.horizontal_direction(release, heading_rad);
        match planet.surface() {
            Some(e) => {
                let ground = Geodetic::new(release.latitude_rad, release.longitude_rad, 0.0);
                let e1 = planet.position(&ground).normalize();
                let e2 = (h - e1 * h.dot(&e1)).normalize();
                (e1, e2, mean_radius_of_curvature(&e, release.latitude_rad))
            }
            None => (Vector3::zeros(), h, 0.0),
        }
    }

    /// The downrange of `planet` for a release at `release` with heading `heading_rad`,
    /// measured from `site`.
    pub fn new(planet: &Planet, release: &Geodetic, heading_rad: f64, site: &Geodetic) -> Self {
        let (e1, e2, radius_m) = Self::plane(planet, release, heading_rad);
        let mut d = Downrange {
            e1,
            e2,
            radius_m,
            origin: 0.0,
            omega_rad_s: planet.omega_rad_s(),
        };
        d.origin = d.raw(&planet.position(site));
        d
    }

    /// The ground point (height 0) at downrange `distance_m` from the release point's ground
    /// position along the great circle of the heading (negative: behind it), the point whose
    /// downrange from the release is `distance_m`; on the flat planet, the point `distance_m`
    /// along the heading.
    pub fn point_along(
        planet: &Planet,
        release: &Geodetic,
        heading_rad: f64,
        distance_m: f64,
    ) -> Geodetic {
        let (e1, e2, radius_m) = Self::plane(planet, release, heading_rad);
        match planet.surface() {
            Some(e) => {
                let (s, c) = (distance_m / radius_m).sin_cos();
                let d = e1 * c + e2 * s;
                // where the ray from the centre along d meets the ellipsoid
                let a = e.semi_major_axis_m;
                let b = e.semi_minor_axis_m();
                let k = ((d.x * d.x + d.y * d.y) / (a * a) + d.z * d.z / (b * b)).sqrt();
                let g = e.ecef_to_geodetic(&(d / k));
                Geodetic::new(g.latitude_rad, g.longitude_rad, 0.0)
            }
            None => {
                let r = planet.position(&Geodetic::new(
                    release.latitude_rad,
                    release.longitude_rad,
                    0.0,
                )) + e2 * distance_m;
                let g = planet.geodetic(0.0, &Vector3::new(r.x, r.y, 0.0));
                Geodetic::new(g.latitude_rad, g.longitude_rad, 0.0)
            }
        }
    }

    /// The angle (or the flat distance) of a planet-fixed position.
    fn raw(&self, r_ecef: &Vector3<f64>) -> f64 {
        if self.radius_m == 0.0 {
            r_ecef.x * self.e2.x + r_ecef.y * self.e2.y
        } else {
            r_ecef.dot(&self.e2).atan2(r_ecef.dot(&self.e1))
        }
    }

    /// [`Downrange::raw`] and the distance ρ of the position's projection onto the great
    /// circle's plane from the centre (∞ when flat).
    #[inline]
    fn raw_and_radius(&self, r_ecef: &Vector3<f64>) -> (f64, f64) {
        if self.radius_m == 0.0 {
            (self.raw(r_ecef), f64::INFINITY)
        } else {
            let (x, y) = (r_ecef.dot(&self.e1), r_ecef.dot(&self.e2));
            (y.atan2(x), x.hypot(y))
        }
    }

    /// The unwrapped angle (or flat distance) of an inertial position at time `t_s`, next to
    /// `reference` (the previous point's value; the release point's is 0).
    pub fn angle(&self, t_s: f64, r_eci: &Vector3<f64>, reference: f64) -> f64 {
        let r = self.ecef(t_s, r_eci);
        self.unwrap(self.raw(&r), reference)
    }

    /// [`Downrange::angle`] and the distance ρ \[m\] of the planet-fixed position's
    /// projection onto the great circle's plane from the centre (∞ on the flat planet, whose
    /// distance is not unwrapped). A later position whose planet-fixed displacement from this
    /// one is at most d < ρ has an angle within asin(d/ρ) of this one: while d ≤ ρ/10 the
    /// angle moves less than 0.101 rad, and any point of that stretch is as good a
    /// `reference` as the previous one (the same unwrapped result).
    pub fn angle_and_radius(&self, t_s: f64, r_eci: &Vector3<f64>, reference: f64) -> (f64, f64) {
        let r = self.ecef(t_s, r_eci);
        let (a, rho) = self.raw_and_radius(&r);
        (self.unwrap(a, reference), rho)
    }

    /// The planet-fixed position of an inertial one at time `t_s`.
    #[inline]
    fn ecef(&self, t_s: f64, r_eci: &Vector3<f64>) -> Vector3<f64> {
        if self.omega_rad_s == 0.0 {
            *r_eci
        } else {
            eci_to_ecef(t_s, self.omega_rad_s) * r_eci
        }
    }

    /// The raw angle `a` moved by whole turns next to `reference` (flat: `a`).
    #[inline]
    fn unwrap(&self, a: f64, reference: f64) -> f64 {
        if self.radius_m == 0.0 {
            a
        } else {
            let tau = std::f64::consts::TAU;
            a + tau * ((reference - a) / tau).round()
        }
    }

    /// The downrange distance \[m\] of an unwrapped angle from [`Downrange::angle`].
    pub fn distance(&self, angle: f64) -> f64 {
        if self.radius_m == 0.0 {
            angle - self.origin
        } else {
            self.radius_m * (angle - self.origin)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::{WGS84_GM, WGS84_OMEGA};

    fn wgs84() -> Planet {
        Planet::Ellipsoid {
            ellipsoid: Ellipsoid::WGS84,
            omega_rad_s: WGS84_OMEGA,
            gravity: GravityModel::j2_wgs84(),
        }
    }

    fn sphere(omega: f64) -> Planet {
        Planet::Sphere {
            radius_m: 6_371_000.0,
            mu_m3_s2: WGS84_GM,
            omega_rad_s: omega,
        }
    }

    /// ECI → geodetic → ECI round trips on both surfaces, at several times (the longitude
    /// turns with the planet), within 1 mm (the fast method's bound).
    #[test]
    fn round_trip_eci_geodetic() {
        for planet in [sphere(0.0), sphere(WGS84_OMEGA), wgs84()] {
            for &lat in &[-89.9, -45.0, 0.0, 12.3, 37.1, 89.9] {
                for &lon in &[-179.0, -6.73, 0.0, 100.0] {
                    for &h in &[-1000.0, 0.0, 4000.0, 100_000.0, 1.0e6] {
                        let p = Geodetic::from_degrees(lat, lon, h);
                        let r = planet.position(&p);
                        let back = planet.geodetic(0.0, &r);
                        let r2 = planet.position(&back);
                        assert!((r2 - r).norm() < 1e-3, "{planet:?} {lat} {lon} {h}");
                        assert!((back.height_m - h).abs() < 1e-3);
                        // at t, the same ECI point lies ωt further west
                        let t = 1000.0;
                        let g = planet.geodetic(t, &r);
                        let dlon = wrap_angle(p.longitude_rad - g.longitude_rad);
                        let expected = planet.omega_rad_s() * t;
                        assert!((dlon - expected).abs() < 1e-9, "{dlon} vs {expected}");
                    }
                }
            }
        }
    }

    /// The fast geodetic height against edl-core's converged routine (1e-8 m), the latitude
    /// to 1e-9 rad, −10 km … 1000 km.
    #[test]
    fn fast_geodetic_matches_the_converged_routine() {
        let e = Ellipsoid::WGS84;
        for &lat in &[
            -90.0, -89.9, -80.0, -30.0, 0.0, 0.5, 37.1, 60.0, 89.0, 89.99, 90.0,
        ] {
            for &h in &[-1.0e4, 0.0, 9144.0, 3.0e4, 1.0e5, 4.0e5, 1.0e6] {
                for &lon in &[-179.0, -6.73, 0.0, 20.0, 90.0] {
                    let r = e.geodetic_to_ecef(&Geodetic::from_degrees(lat, lon, h));
                    let exact = e.ecef_to_geodetic(&r);
                    let fast = fast_geodetic(&e, &r);
                    assert!((fast.height_m - exact.height_m).abs() < 1e-8, "{lat} {h}");
                    let lat_fast = fast.sin_lat.atan2(fast.cos_lat);
                    assert!((lat_fast - exact.latitude_rad).abs() < 2e-9, "{lat} {h}");
                    let c_ref = e.ned_to_ecef(exact.latitude_rad, exact.longitude_rad);
                    let c = fast.c_ecef_ned();
                    assert!((c - c_ref).abs().max() < 1e-9, "NED axes at {lat}, {h}");
                }
            }
        }
        // a sphere: closed form
        let s = Ellipsoid::sphere(6_371_000.0);
        let fast = fast_geodetic(&s, &Vector3::new(3.0e6, 4.0e6, 5.0e6));
        assert!((fast.height_m - (50.0e12f64.sqrt() - 6_371_000.0)).abs() < 1e-6);
    }

    /// The initial state by hand: at latitude 0, longitude 0 on the non-rotating sphere,
    /// heading east at 200 m/s with γ = 30°: r = (R + h, 0, 0), v = 200 (sin 30°, cos 30°, 0);
    /// on the rotating sphere ω R adds to the east component; heading north at 45° latitude,
    /// level: v = 200 (−sin 45°, 0, cos 45°).
    #[test]
    fn initial_state_by_hand() {
        let r0 = 6_371_000.0 + 1000.0;
        let p = Geodetic::from_degrees(0.0, 0.0, 1000.0);
        let (r, v) = sphere(0.0).initial_state(&p, 200.0, 30f64.to_radians(), 90f64.to_radians());
        assert!((r - Vector3::new(r0, 0.0, 0.0)).norm() < 1e-9);
        assert!((v - Vector3::new(100.0, 200.0 * 30f64.to_radians().cos(), 0.0)).norm() < 1e-9);
        let (_, v) =
            sphere(WGS84_OMEGA).initial_state(&p, 200.0, 30f64.to_radians(), 90f64.to_radians());
        assert!(
            (v - Vector3::new(
                100.0,
                200.0 * 30f64.to_radians().cos() + WGS84_OMEGA * r0,
                0.0
            ))
            .norm()
                < 1e-9
        );
        let p = Geodetic::from_degrees(45.0, 0.0, 0.0);
        let (r, v) = sphere(0.0).initial_state(&p, 200.0, 0.0, 0.0);
        let s = 0.5f64.sqrt();
        assert!((r - Vector3::new(6_371_000.0 * s, 0.0, 6_371_000.0 * s)).norm() < 1e-6);
        assert!((v - Vector3::new(-200.0 * s, 0.0, 200.0 * s)).norm() < 1e-9);
        // the Earth-relative velocity gives back the NED components
        let planet = wgs84();
        let p = Geodetic::from_degrees(37.1, -6.73, 30_000.0);
        let (r, v) = planet.initial_state(&p, 100.0, -20f64.to_radians(), 250f64.to_radians());
        let l = planet.local(&r);
        let vr = planet.earth_relative_velocity(&r, &v);
        let (n, e) = l.north_east(&vr);
        let c = 100.0 * 20f64.to_radians().cos();
        assert!((n - c * 250f64.to_radians().cos()).abs() < 1e-6);
        assert!((e - c * 250f64.to_radians().sin()).abs() < 1e-6);
        assert!((vr.dot(&l.up) + 100.0 * 20f64.to_radians().sin()).abs() < 1e-6);
    }

    /// North/east on the sphere by hand: 1° of latitude north of the equator is R·π/180 north;
    /// 1° of longitude east along the equator is R·π/180 east; on the ellipsoid, the meridian
    /// quadrant of WGS-84 is 10 001 965.729 m and 1° along the equator a·π/180.
    #[test]
    fn north_east_by_hand() {
        let r = 6_371_000.0;
        let deg = std::f64::consts::PI / 180.0;
        let site = Geodetic::from_degrees(0.0, 0.0, 0.0);
        let s = sphere(0.0);
        let (n, e) = s.north_east(&site, &Geodetic::from_degrees(1.0, 0.0, 5000.0));
        assert!((n - r * deg).abs() < 1e-6 && e.abs() < 1e-6, "{n} {e}");
        let (n, e) = s.north_east(&site, &Geodetic::from_degrees(0.0, 1.0, 0.0));
        assert!(n.abs() < 1e-6 && (e - r * deg).abs() < 1e-6);
        // 90° away: a quarter circle, due north-west at 45° heading from (0, 0) to (45°N, ... )
        let (d, az) = s.distance_bearing(&site, &Geodetic::from_degrees(0.0, -90.0, 0.0));
        assert!((d - r * std::f64::consts::FRAC_PI_2).abs() < 1e-6);
        assert!((az.to_degrees() - 270.0).abs() < 1e-9);
        let w = wgs84();
        let (d, az) = w.distance_bearing(&site, &Geodetic::from_degrees(90.0, 0.0, 0.0));
        assert!((d - 10_001_965.729).abs() < 1e-3, "{d}");
        assert!(az.abs() < 1e-12);
        let (n, e) = w.north_east(&site, &Geodetic::from_degrees(0.0, 1.0, 0.0));
        assert!(
            n.abs() < 1e-6 && (e - 6_378_137.0 * deg).abs() < 1e-6,
            "{n} {e}"
        );
        // small offsets: north = M Δφ, east = N cos φ Δλ (to second order)
        let site = Geodetic::from_degrees(37.1, -6.73, 0.0);
        let e2 = Ellipsoid::WGS84.eccentricity_squared();
        let sl = site.latitude_rad.sin();
        let nn = 6_378_137.0 / (1.0 - e2 * sl * sl).sqrt();
        let m = 6_378_137.0 * (1.0 - e2) / (1.0 - e2 * sl * sl).powf(1.5);
        let dd = 1e-5;
        let p = Geodetic::new(site.latitude_rad + dd, site.longitude_rad, 0.0);
        let (n, e) = w.north_east(&site, &p);
        assert!(
            (n - m * dd).abs() < 1e-4 && e.abs() < 1e-6,
            "{n} {}",
            m * dd
        );
        let p = Geodetic::new(site.latitude_rad, site.longitude_rad + dd, 0.0);
        let (_, e) = w.north_east(&site, &p);
        assert!((e - nn * site.latitude_rad.cos() * dd).abs() < 1e-4);
    }

    /// Bearings are clockwise from north in [0°, 360°): north 0, east 90, south 180, west 270.
    #[test]
    fn bearing_convention() {
        let site = Geodetic::from_degrees(10.0, 20.0, 0.0);
        for planet in [sphere(0.0), wgs84()] {
            for (dlat, dlon, expected) in [
                (0.1, 0.0, 0.0),
                (0.0, 0.1, 90.0),
                (-0.1, 0.0, 180.0),
                (0.0, -0.1, 270.0),
            ] {
                let p = Geodetic::from_degrees(10.0 + dlat, 20.0 + dlon, 0.0);
                let (_, az) = planet.distance_bearing(&site, &p);
                // east/west along a parallel bends poleward: within 0.02° of 90/270
                assert!((az.to_degrees() - expected).abs() < 0.02, "{az} {expected}");
                assert!((0.0..std::f64::consts::TAU).contains(&az));
            }
        }
        let flat = Planet::Flat {
            gravity_m_s2: 9.81,
            origin_latitude_rad: 0.3,
            origin_longitude_rad: 0.1,
        };
        let site = flat.geodetic(0.0, &Vector3::zeros());
        let p = flat.geodetic(0.0, &Vector3::new(-30.0, -40.0, 10.0));
        let (d, az) = flat.distance_bearing(&site, &p);
        assert!((d - 50.0).abs() < 1e-9);
        assert!((az.to_degrees() - (180.0 + 36.869_897_645_844_02)).abs() < 1e-9);
        let (n, e) = flat.north_east(&site, &p);
        assert!((n + 40.0).abs() < 1e-9 && (e + 30.0).abs() < 1e-9);
    }

    /// The downrange on the sphere is R·θ along the great circle of the heading, from the site.
    #[test]
    fn downrange_on_the_great_circle() {
        let s = sphere(0.0);
        let release = Geodetic::from_degrees(0.0, 0.0, 0.0);
        let site = Geodetic::from_degrees(0.0, -1.0, 0.0);
        let d = Downrange::new(&s, &release, std::f64::consts::FRAC_PI_2, &site);
        let r = s.position(&Geodetic::from_degrees(0.0, 2.0, 3000.0));
        let a = d.angle(0.0, &r, 0.0);
        let deg = std::f64::consts::PI / 180.0;
        assert!((d.distance(a) - 6_371_000.0 * 3.0 * deg).abs() < 1e-6);
        // unwrapped over a revolution
        let r = s.position(&Geodetic::from_degrees(0.0, -170.0, 0.0));
        let a = d.angle(0.0, &r, 3.0);
        assert!((d.distance(a) - 6_371_000.0 * 191.0 * deg).abs() < 1e-6);
        // with the radius: the same angle; ρ of a point 10° north of the equatorial plane of
        // the great circle (the equator) at height 3 km is (R + 3 km)·cos 10°
        let r = s.position(&Geodetic::from_degrees(10.0, 2.0, 3000.0));
        let (a2, rho) = d.angle_and_radius(0.0, &r, 0.0);
        assert_eq!(a2.to_bits(), d.angle(0.0, &r, 0.0).to_bits());
        assert!(
            (rho - 6_374_000.0 * (10.0 * deg).cos()).abs() < 1e-6,
            "{rho}"
        );
        // flat: no unwrapping, ρ infinite
        let flat = Planet::Flat {
            gravity_m_s2: 9.81,
            origin_latitude_rad: 0.0,
            origin_longitude_rad: 0.0,
        };
        let d = Downrange::new(&flat, &release, 0.0, &release);
        let (a, rho) = d.angle_and_radius(0.0, &Vector3::new(3.0, 4.0, 5.0), 1e9);
        assert_eq!((a, rho), (4.0, f64::INFINITY));
    }
}
