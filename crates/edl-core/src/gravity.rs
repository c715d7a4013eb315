//! Gravitation models behind one trait, [`Gravitation`], selectable by name in case files
//! through [`GravityModel`].
//!
//! All models return the **gravitational** acceleration (mass attraction only, no centrifugal
//! term) at an ECEF position, in ECEF axes [m/s²]. A simulator integrating in an inertial frame
//! uses it as is (rotating the vector into ECI axes); one integrating in the rotating frame adds
//! the centrifugal and Coriolis terms itself.
//!
//! # Point mass
//! `g = −μ r / |r|³`.
//!
//! # J2
//! The form of NASA/TM-2015-218675 (the NESC check-cases, refdata/nesc/README.md), with
//! R the reference (equatorial) radius:
//!
//! ```text
//! g_x = −μ x / |r|³ · [1 − 1.5 J2 (R/|r|)² (5 z²/|r|² − 1)]
//! g_y = −μ y / |r|³ · [1 − 1.5 J2 (R/|r|)² (5 z²/|r|² − 1)]
//! g_z = −μ z / |r|³ · [1 − 1.5 J2 (R/|r|)² (5 z²/|r|² − 3)]
//! ```
//!
//! # WGS-84 normal gravity
//! Somigliana's closed formula for the normal gravity on the ellipsoid (NIMA TR8350.2,
//! 3rd ed. 2000, eq. 4-1), with γ_e = 9.7803253359 m/s² and γ_p = 9.8321849378 m/s²
//! (table 3.4), and its second-order height dependence (eq. 4-3):
//!
//! ```text
//! γ(φ)    = γ_e (1 + k sin²φ) / √(1 − e² sin²φ),      k = b γ_p / (a γ_e) − 1 = 0.00193185265241
//! γ(φ, h) = γ(φ) [1 − (2/a)(1 + f + m − 2 f sin²φ) h + (3/a²) h²],   m = ω² a² b / GM
//! ```
//!
//! Normal gravity *includes* the centrifugal acceleration of the rotating Earth and points
//! along the inward ellipsoid normal (the small curvature of the normal plumb line above the
//! ellipsoid is neglected, as in the formula itself). The height series is meant for the
//! atmosphere: its truncation error grows like 4 (h/a)³, about 1 × 10⁻³ relative at 400 km.
//! Measured against the J2 field (which is the normal field up to J4 ≈ 2 × 10⁻⁶), the
//! gravitation vector of this model differs by ≤ 1.3 × 10⁻⁵ relative up to 10 km, ≤ 7 × 10⁻⁵
//! at 80 km and ≤ 2.1 × 10⁻⁴ at 200 km, mostly in direction (the plumb-line curvature); the
//! J2 model is the better choice for high or long flights, this one follows the paper's
//! "gravity as a function of latitude and altitude".
//!
//! The gravitational vector of [`GravityModel::Wgs84Normal`] is therefore obtained by removing
//! the centrifugal acceleration `a_cf = −ω × (ω × r) = ω² (x, y, 0)`:
//!
//! ```text
//! g_gravity      = −γ(φ, h) û                 (û: outward ellipsoid normal at (φ, λ))
//! g_gravitation  = g_gravity − a_cf = −γ(φ, h) û + ω × (ω × r) = −γ(φ, h) û − ω² (x, y, 0)
//! ```
//!
//! so that `gravitation + centrifugal` gives back exactly the normal gravity vector.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::constants::{WGS84_A, WGS84_B, WGS84_GM, WGS84_J2, WGS84_OMEGA};
use crate::error::CoreError;
use crate::geodesy::Ellipsoid;

/// WGS-84 normal gravity at the equator γ_e [m/s²] (NIMA TR8350.2, table 3.4).
pub const WGS84_GAMMA_EQUATOR: f64 = 9.780_325_335_9;
/// WGS-84 normal gravity at the poles γ_p [m/s²] (NIMA TR8350.2, table 3.4).
pub const WGS84_GAMMA_POLE: f64 = 9.832_184_937_8;

/// Gravitational acceleration (NOT including the centrifugal term) at an ECEF position
/// [m/s²], in ECEF axes.
pub trait Gravitation {
    /// The gravitational acceleration at `r_ecef` \[m\] (ECEF axes) \[m/s²\].
    fn acceleration(&self, r_ecef: &Vector3<f64>) -> Vector3<f64>;
}

/// A gravity model, selectable by name in case files:
/// `PointMass(mu_m3_s2: 3.986004418e14)`,
/// `J2(mu_m3_s2: 3.986004418e14, j2: 1.08262982e-3, radius_m: 6378137.0)`, `Wgs84Normal`.
///
/// `#[non_exhaustive]` like the other configuration enums: the simulators' case validation
/// rejects a model it does not know with a case error naming `gravity` and the variant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum GravityModel {
    /// Point mass `−μ r/|r|³`.
    PointMass {
        /// Gravitational parameter μ = GM [m³/s²].
        mu_m3_s2: f64,
    },
    /// Point mass plus the J2 zonal term (NESC form, see the module documentation).
    J2 {
        /// Gravitational parameter μ = GM [m³/s²].
        mu_m3_s2: f64,
        /// Second zonal harmonic J2 [-].
        j2: f64,
        /// Reference radius R of the harmonic \[m\].
        radius_m: f64,
    },
    /// WGS-84 normal gravity (Somigliana with height), with the centrifugal term removed.
    Wgs84Normal,
}

impl GravityModel {
    /// Point mass with the WGS-84 GM.
    pub fn point_mass_wgs84() -> Self {
        GravityModel::PointMass { mu_m3_s2: WGS84_GM }
    }

    /// J2 with the WGS-84 GM, J2 and semi-major axis (the NESC check-case model).
    pub fn j2_wgs84() -> Self {
        GravityModel::J2 {
            mu_m3_s2: WGS84_GM,
            j2: WGS84_J2,
            radius_m: WGS84_A,
        }
    }

    /// Rejects a non-finite or non-positive μ or reference radius and a non-finite J2.
    pub fn validate(&self) -> Result<(), CoreError> {
        let positive = |parameter: &'static str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(CoreError::InvalidGravityModel {
                    parameter,
                    value,
                    requirement: "must be finite and positive",
                })
            }
        };
        match *self {
            GravityModel::PointMass { mu_m3_s2 } => positive("mu_m3_s2", mu_m3_s2),
            GravityModel::J2 {
                mu_m3_s2,
                j2,
                radius_m,
            } => {
                positive("mu_m3_s2", mu_m3_s2)?;
                positive("radius_m", radius_m)?;
                if j2.is_finite() {
                    Ok(())
                } else {
                    Err(CoreError::InvalidGravityModel {
                        parameter: "j2",
                        value: j2,
                        requirement: "must be finite",
                    })
                }
            }
            GravityModel::Wgs84Normal => Ok(()),
        }
    }
}

impl Default for GravityModel {
    /// The NESC check-case model, [`GravityModel::j2_wgs84`].
    fn default() -> Self {
        GravityModel::j2_wgs84()
    }
}

impl Gravitation for GravityModel {
    /// Enum dispatch. At the Earth's centre (|r| = 0) every model returns zero instead of NaN.
    #[inline]
    fn acceleration(&self, r_ecef: &Vector3<f64>) -> Vector3<f64> {
        match *self {
            GravityModel::PointMass { mu_m3_s2 } => point_mass_acceleration(mu_m3_s2, r_ecef),
            GravityModel::J2 {
                mu_m3_s2,
                j2,
                radius_m,
            } => j2_acceleration(mu_m3_s2, j2, radius_m, r_ecef),
            GravityModel::Wgs84Normal => wgs84_normal_gravitation(r_ecef),
        }
    }
}

/// Point-mass gravitation `−μ r/|r|³` [m/s²]; zero at |r| = 0.
#[inline]
pub fn point_mass_acceleration(mu_m3_s2: f64, r: &Vector3<f64>) -> Vector3<f64> {
    let r2 = r.norm_squared();
    if r2 == 0.0 {
        return Vector3::zeros();
    }
    let rn = r2.sqrt();
    r * (-mu_m3_s2 / (r2 * rn))
}

/// J2 gravitation in the NESC form (module documentation) [m/s²]; zero at |r| = 0.
#[inline]
pub fn j2_acceleration(mu_m3_s2: f64, j2: f64, radius_m: f64, r: &Vector3<f64>) -> Vector3<f64> {
    let r2 = r.norm_squared();
    if r2 == 0.0 {
        return Vector3::zeros();
    }
    let rn = r2.sqrt();
    // the point mass's factor exactly (J2 = 0 gives its bits), 1/|r|² once for the rest
    let k = -mu_m3_s2 / (r2 * rn);
    let inv_r2 = 1.0 / r2;
    let c = 1.5 * j2 * radius_m * radius_m * inv_r2;
    let z2 = 5.0 * r.z * r.z * inv_r2;
    let fxy = 1.0 - c * (z2 - 1.0);
    let fz = 1.0 - c * (z2 - 3.0);
    Vector3::new(k * r.x * fxy, k * r.y * fxy, k * r.z * fz)
}

/// Somigliana constant k = b γ_p / (a γ_e) − 1 of WGS-84 [-], as published in NIMA TR8350.2
/// (table 3.4 and eq. 4-4): 0.00193185265241. Computing it from the rounded γ_e and γ_p gives
/// 0.00193185264640 (6 × 10⁻¹² lower, the rounding of γ_p to 10 decimals); the published value
/// comes from the defining constants and is used here, so γ(90°) = 9.83218493787 m/s².
pub const WGS84_SOMIGLIANA_K: f64 = 0.001_931_852_652_41;

/// WGS-84 m = ω² a² b / GM [-] (NIMA TR8350.2 table 3.4 lists 0.00344978650684).
pub const WGS84_M: f64 = WGS84_OMEGA * WGS84_OMEGA * WGS84_A * WGS84_A * WGS84_B / WGS84_GM;

/// Somigliana normal gravity magnitude with height correction (includes centrifugal) [m/s²]
/// at geodetic latitude `latitude_rad` and ellipsoidal height `height_m` (NIMA TR8350.2
/// eqs. 4-1 and 4-3, see the module documentation).
#[inline]
pub fn wgs84_normal_gravity(latitude_rad: f64, height_m: f64) -> f64 {
    let e = Ellipsoid::WGS84;
    let a = e.semi_major_axis_m;
    let f = e.flattening;
    let e2 = e.eccentricity_squared();
    let s2 = {
        let s = latitude_rad.sin();
        s * s
    };
    let gamma_surface =
        WGS84_GAMMA_EQUATOR * (1.0 + WGS84_SOMIGLIANA_K * s2) / (1.0 - e2 * s2).sqrt();
    let m = WGS84_M;
    gamma_surface
        * (1.0 - 2.0 / a * (1.0 + f + m - 2.0 * f * s2) * height_m
            + 3.0 / (a * a) * height_m * height_m)
}

/// WGS-84 normal gravity *vector* (includes the centrifugal term) at an ECEF position,
/// ECEF axes [m/s²]: `−γ(φ, h) û` along the inward ellipsoid normal.
pub fn wgs84_normal_gravity_vector(r_ecef: &Vector3<f64>) -> Vector3<f64> {
    let e = Ellipsoid::WGS84;
    let p = e.ecef_to_geodetic(r_ecef);
    let gamma = wgs84_normal_gravity(p.latitude_rad, p.height_m);
    -gamma * e.up_ecef(p.latitude_rad, p.longitude_rad)
}

/// Centrifugal acceleration of the WGS-84 rotating frame `−ω × (ω × r) = ω² (x, y, 0)` [m/s²].
pub fn wgs84_centrifugal_acceleration(r_ecef: &Vector3<f64>) -> Vector3<f64> {
    let w2 = WGS84_OMEGA * WGS84_OMEGA;
    Vector3::new(w2 * r_ecef.x, w2 * r_ecef.y, 0.0)
}

/// Gravitation of [`GravityModel::Wgs84Normal`]: normal gravity minus the centrifugal term,
/// `−γ(φ, h) û − ω² (x, y, 0)` [m/s²]; zero at |r| = 0.
pub fn wgs84_normal_gravitation(r_ecef: &Vector3<f64>) -> Vector3<f64> {
    if r_ecef.norm_squared() == 0.0 {
        return Vector3::zeros();
    }
    wgs84_normal_gravity_vector(r_ecef) - wgs84_centrifugal_acceleration(r_ecef)
}
