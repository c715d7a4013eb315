//! Landing dispersion statistics of a study: mean landing point, covariance in the local
//! tangent plane, σ and containment ellipses with their empirical containment, CEP, the
//! farthest landing.
//!
//! # Mean and plane
//! The landing points are (latitude, longitude) pairs of the completed runs (the metrics
//! `landing.latitude_deg`, `landing.longitude_deg`). The mean landing point m is the point
//! about which the landing points' azimuthal equidistant coordinates (east, north)
//! ([`edl_core::tangent_plane::TangentPlane`]) average to zero: found by fixed-point iteration
//! from the normalised mean of the points' unit vectors on the sphere (which is defined across
//! the antimeridian, unlike a mean of longitudes): project the points into the plane at the
//! current m, move m to the plane point of their mean, until it moves by less than 0.1 mm (at
//! most [`MEAN_ITERATIONS`]). The statistics below are in metres in that plane; the surface is
//! the case's (WGS-84, or its sphere).
//!
//! # Covariance and ellipses
//! Σ = 1/(n − 1) Σᵢ xᵢ xᵢᵀ with x = (east, north) about m. Its eigenvalues
//! λ₁,₂ = (Σ_ee + Σ_nn)/2 ± √(((Σ_ee − Σ_nn)/2)² + Σ_en²) (λ₁ ≥ λ₂) are the variances along the
//! principal axes; the major axis points at the azimuth θ = 90° − ½ atan2(2 Σ_en, Σ_ee − Σ_nn)
//! from north, reported in [0°, 180°). The ellipse of Mahalanobis radius k,
//! {x : xᵀ Σ⁻¹ x ≤ k²}, has semi-axes k √λ₁ and k √λ₂; for a bivariate normal it holds
//! P = 1 − exp(−k²/2) (the χ² distribution with 2 degrees of freedom has this closed-form
//! CDF): 39.35 %, 86.47 %, 98.89 % for k = 1, 2, 3. The ellipse of a requested containment
//! probability p has k² = −2 ln(1 − p) (the χ²₂ quantile, closed form). For every ellipse the
//! empirical containment (the fraction of the landing points with xᵀ Σ⁻¹ x ≤ k²) is given with
//! its 95 % Wilson interval: where that interval misses P the cloud is not normal.
//! A degenerate cloud (all points on a line, or identical) has λ₂ ≈ 0: the eigenvalues used
//! in Σ⁻¹ are floored at (1 mm)², so the points on the line count as inside and the ellipse
//! degenerates to a segment (a decision: the zero-width ellipse of the exact formula holds
//! nothing off the line, which is right, and divides by zero, which is not).
//!
//! # CEP and the farthest landing
//! CEP50 and CEP95: the 50th and 95th percentiles (type 7, as the statistics) of the distances
//! of the landing points from m in the plane (empirical, no normal assumption). The farthest
//! landing is the one farthest from m (lowest run index on a tie).
//!
//! # Outlines
//! [`Ellipse::outline`] gives an ellipse as a closed ring of [`OUTLINE_VERTICES`] + 1
//! (longitude, latitude) positions, counter-clockwise seen from above (RFC 7946 §3.1.6 for an
//! exterior ring), each vertex mapped from the plane to the surface by the direct geodesic.

use edl_core::geodesy::{Ellipsoid, Geodetic};
use edl_core::tangent_plane::TangentPlane;
use rayon::prelude::*;

use crate::stats;

/// Most iterations of the mean landing point's fixed point (it converges in two or three).
pub const MEAN_ITERATIONS: usize = 20;
/// Vertices of an ellipse outline (the ring closes with a copy of the first).
pub const OUTLINE_VERTICES: usize = 72;
/// The σ multiples whose ellipses are always reported.
pub const SIGMA_LEVELS: [f64; 3] = [1.0, 2.0, 3.0];
/// The containment probabilities reported when the study gives none.
pub const DEFAULT_PROBABILITIES: [f64; 3] = [0.5, 0.95, 0.99];
/// Floor of the principal variances in Σ⁻¹ \[m²\] (module docs).
const VARIANCE_FLOOR_M2: f64 = 1e-6;

/// One landing point: the run and where it landed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LandingPoint {
    /// Run index.
    pub run: usize,
    /// Geodetic latitude \[deg\].
    pub latitude_deg: f64,
    /// Longitude \[deg\].
    pub longitude_deg: f64,
}

impl LandingPoint {
    /// The point as a geodetic position (height 0).
    pub fn geodetic(&self) -> Geodetic {
        Geodetic::from_degrees(self.latitude_deg, self.longitude_deg, 0.0)
    }
}

/// One ellipse with its containment.
#[derive(Clone, Debug, PartialEq)]
pub struct Ellipse {
    /// `1σ`, `2σ`, `3σ`, or the requested probability (`95 %`).
    pub label: String,
    /// Mahalanobis radius k.
    pub k: f64,
    /// What it holds for a bivariate normal, 1 − exp(−k²/2).
    pub probability: f64,
    /// Semi-major axis k √λ₁ \[m\].
    pub semi_major_m: f64,
    /// Semi-minor axis k √λ₂ \[m\].
    pub semi_minor_m: f64,
    /// Azimuth of the major axis from north, clockwise, [0°, 180°).
    pub orientation_deg: f64,
    /// Landing points inside (xᵀ Σ⁻¹ x ≤ k²).
    pub inside: usize,
    /// Landing points in all.
    pub n: usize,
    /// 95 % Wilson interval of the empirical containment inside / n.
    pub wilson: (f64, f64),
}

impl Ellipse {
    /// The empirical containment inside / n.
    pub fn containment(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.inside as f64 / self.n as f64
        }
    }

    /// The outline in the plane: (east, north) of vertex j of `count`, counter-clockwise.
    pub fn plane_outline(&self, count: usize) -> Vec<(f64, f64)> {
        let theta = self.orientation_deg.to_radians();
        // Unit vectors of the axes in (east, north): major at azimuth θ.
        let (major_e, major_n) = (theta.sin(), theta.cos());
        let (minor_e, minor_n) = (-major_n, major_e);
        (0..count)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / count as f64;
                let (a, b) = (self.semi_major_m * t.cos(), self.semi_minor_m * t.sin());
                (a * major_e + b * minor_e, a * major_n + b * minor_n)
            })
            .collect()
    }

    /// The closed outline as (longitude, latitude) in degrees, counter-clockwise seen from
    /// above (module docs).
    pub fn outline(&self, plane: &TangentPlane) -> Vec<[f64; 2]> {
        let mut ring: Vec<[f64; 2]> = self
            .plane_outline(OUTLINE_VERTICES)
            .into_iter()
            .map(|(e, n)| {
                let g = plane.geodetic(e, n);
                [g.longitude_rad.to_degrees(), g.latitude_rad.to_degrees()]
            })
            .collect();
        // Unwrap longitudes along the ring so that an ellipse across the antimeridian is one
        // ring (a longitude beyond ±180° is what RFC 7946 §3.1.9 asks to avoid by splitting;
        // tools read the unwrapped ring as the intended shape, see the geojson module).
        for j in 1..ring.len() {
            let d = ring[j][0] - ring[j - 1][0];
            ring[j][0] -= 360.0 * (d / 360.0).round();
        }
        if let Some(&first) = ring.first() {
            ring.push(first);
        }
        // The parametrisation turns from the major axis towards the minor axis, which is the
        // major axis turned 90° counter-clockwise in (east, north): counter-clockwise.
        ring
    }
}

/// The dispersion of a set of landing points.
#[derive(Clone, Debug, PartialEq)]
pub struct Dispersion {
    /// Landing points used.
    pub n: usize,
    /// The tangent plane at the mean landing point (its origin is the mean).
    pub plane: TangentPlane,
    /// (east, north) of each landing point about the mean \[m\], in input order.
    pub offsets: Vec<(f64, f64)>,
    /// The runs of the points, in input order.
    pub runs: Vec<usize>,
    /// Covariance [[Σ_ee, Σ_en], [Σ_en, Σ_nn]] \[m²\].
    pub covariance: [[f64; 2]; 2],
    /// The principal variances λ₁ ≥ λ₂ \[m²\].
    pub eigenvalues: [f64; 2],
    /// Azimuth of the major axis from north [0°, 180°).
    pub orientation_deg: f64,
    /// The 1σ, 2σ and 3σ ellipses.
    pub sigma_ellipses: Vec<Ellipse>,
    /// The ellipses of the requested containment probabilities.
    pub probability_ellipses: Vec<Ellipse>,
    /// Empirical CEP50 \[m\].
    pub cep50_m: f64,
    /// Empirical CEP95 \[m\].
    pub cep95_m: f64,
    /// The run farthest from the mean and its distance \[m\].
    pub farthest: (usize, f64),
}

/// `36.562940° N, 7.388117° W`: a latitude and longitude for the reports.
pub fn lat_lon_text(latitude_deg: f64, longitude_deg: f64) -> String {
    let ns = if latitude_deg < 0.0 { 'S' } else { 'N' };
    let ew = if longitude_deg < 0.0 { 'W' } else { 'E' };
    format!(
        "{:.6}° {ns}, {:.6}° {ew}",
        latitude_deg.abs(),
        longitude_deg.abs()
    )
}

/// A mean landing point's latitude and longitude \[deg\].
pub fn mean_degrees(d: &Dispersion) -> (f64, f64) {
    (
        d.plane.origin.latitude_rad.to_degrees(),
        d.plane.origin.longitude_rad.to_degrees(),
    )
}

/// The normalised mean of the points' unit vectors on the sphere (a start for the mean).
fn sphere_mean(points: &[LandingPoint]) -> Option<Geodetic> {
    let (mut x, mut y, mut z) = (0.0, 0.0, 0.0);
    for p in points {
        let (sf, cf) = p.latitude_deg.to_radians().sin_cos();
        let (sl, cl) = p.longitude_deg.to_radians().sin_cos();
        x += cf * cl;
        y += cf * sl;
        z += sf;
    }
    let r = (x * x + y * y + z * z).sqrt();
    (r > 1e-9 * points.len() as f64).then(|| Geodetic::new(z.atan2(x.hypot(y)), y.atan2(x), 0.0))
}

fn project(plane: &TangentPlane, points: &[LandingPoint]) -> Vec<(f64, f64)> {
    points
        .par_iter()
        .with_min_len(256)
        .map(|p| plane.east_north(&p.geodetic()))
        .collect()
}

fn mean_of(x: &[(f64, f64)]) -> (f64, f64) {
    let n = x.len() as f64;
    let (se, sn) = x
        .iter()
        .fold((0.0, 0.0), |(a, b), &(e, nn)| (a + e, b + nn));
    (se / n, sn / n)
}

/// Mahalanobis radius k of a containment probability p: k² = −2 ln(1 − p).
pub fn k_of_probability(p: f64) -> f64 {
    (-2.0 * (-p).ln_1p()).sqrt()
}

/// The bivariate-normal probability of the ellipse of Mahalanobis radius k: 1 − exp(−k²/2).
pub fn probability_of_k(k: f64) -> f64 {
    -(-0.5 * k * k).exp_m1()
}

/// A containment label: `95 %`, `99.9 %`.
pub fn percent_label(p: f64) -> String {
    let x = p * 100.0;
    let mut s = format!("{x:.4}");
    while s.ends_with('0') {
        s.pop();
    }
    if s.ends_with('.') {
        s.pop();
    }
    format!("{s} %")
}

impl Dispersion {
    /// The dispersion of `points` on `ellipsoid`, with ellipses for the containment
    /// `probabilities` (each in (0, 1)). None with fewer than 3 points or when the points do
    /// not give finite statistics (module docs).
    pub fn compute(
        points: &[LandingPoint],
        ellipsoid: Ellipsoid,
        probabilities: &[f64],
    ) -> Option<Dispersion> {
        if points.len() < 3
            || points
                .iter()
                .any(|p| !(p.latitude_deg.is_finite() && p.longitude_deg.is_finite()))
        {
            return None;
        }
        let mut plane = TangentPlane::new(ellipsoid, sphere_mean(points)?);
        let mut offsets = project(&plane, points);
        for _ in 0..MEAN_ITERATIONS {
            let (me, mn) = mean_of(&offsets);
            if !(me.is_finite() && mn.is_finite()) {
                return None;
            }
            if me.hypot(mn) < 1e-4 {
                break;
            }
            plane = TangentPlane::new(ellipsoid, plane.geodetic(me, mn));
            offsets = project(&plane, points);
        }
        let n = points.len();
        let (me, mn) = mean_of(&offsets);
        let (mut see, mut snn, mut sen) = (0.0, 0.0, 0.0);
        for &(e, nn) in &offsets {
            let (de, dn) = (e - me, nn - mn);
            see += de * de;
            snn += dn * dn;
            sen += de * dn;
        }
        let d = (n - 1) as f64;
        let (cee, cnn, cen) = (see / d, snn / d, sen / d);
        let half_trace = 0.5 * (cee + cnn);
        let root = (0.5 * (cee - cnn)).hypot(cen);
        let l1 = half_trace + root;
        let l2 = (half_trace - root).max(0.0);
        let phi = 0.5 * (2.0 * cen).atan2(cee - cnn); // major axis from east, counter-clockwise
        let orientation_deg = (90.0 - phi.to_degrees()).rem_euclid(180.0);
        if ![cee, cnn, cen, l1, l2, orientation_deg]
            .iter()
            .all(|x| x.is_finite())
        {
            return None;
        }
        // Mahalanobis distances in the principal frame, the variances floored (module docs).
        let theta = orientation_deg.to_radians();
        let (ue, un) = (theta.sin(), theta.cos());
        let (v1, v2) = (l1.max(VARIANCE_FLOOR_M2), l2.max(VARIANCE_FLOOR_M2));
        let mut d2: Vec<f64> = offsets
            .iter()
            .map(|&(e, nn)| {
                let a = e * ue + nn * un;
                let b = -e * un + nn * ue;
                a * a / v1 + b * b / v2
            })
            .collect();
        d2.sort_by(f64::total_cmp);
        let ellipse = |label: String, k: f64| {
            let inside = d2.partition_point(|&x| x <= k * k);
            Ellipse {
                label,
                k,
                probability: probability_of_k(k),
                semi_major_m: k * l1.sqrt(),
                semi_minor_m: k * l2.sqrt(),
                orientation_deg,
                inside,
                n,
                wilson: stats::wilson_interval(inside, n),
            }
        };
        let sigma_ellipses = SIGMA_LEVELS
            .iter()
            .map(|&k| ellipse(format!("{k}σ"), k))
            .collect();
        let probability_ellipses = probabilities
            .iter()
            .map(|&p| ellipse(percent_label(p), k_of_probability(p)))
            .collect();
        let radii: Vec<f64> = offsets.iter().map(|&(e, nn)| e.hypot(nn)).collect();
        let mut far = (points[0].run, radii[0]);
        for (p, &r) in points.iter().zip(&radii) {
            if r > far.1 {
                far = (p.run, r);
            }
        }
        let mut sorted = radii;
        sorted.sort_by(f64::total_cmp);
        Some(Dispersion {
            n,
            plane,
            offsets,
            runs: points.iter().map(|p| p.run).collect(),
            covariance: [[cee, cen], [cen, cnn]],
            eigenvalues: [l1, l2],
            orientation_deg,
            sigma_ellipses,
            probability_ellipses,
            cep50_m: stats::percentile_sorted(&sorted, 0.5),
            cep95_m: stats::percentile_sorted(&sorted, 0.95),
            farthest: far,
        })
    }

    /// Every ellipse: the σ ellipses, then the requested probabilities.
    pub fn ellipses(&self) -> impl Iterator<Item = &Ellipse> {
        self.sigma_ellipses
            .iter()
            .chain(self.probability_ellipses.iter())
    }

    /// Standard deviations east and north \[m\] and their correlation.
    pub fn std_east_north(&self) -> (f64, f64, f64) {
        let [[ee, en], [_, nn]] = self.covariance;
        let (se, sn) = (ee.sqrt(), nn.sqrt());
        let rho = if se > 0.0 && sn > 0.0 {
            en / (se * sn)
        } else {
            0.0
        };
        (se, sn, rho)
    }

    /// One line for the printed summary and summary.md.
    pub fn summary_line(&self) -> String {
        use crate::output::fmt_sig;
        let (lat, lon) = mean_degrees(self);
        let (se, sn, rho) = self.std_east_north();
        let ellipses: Vec<String> = self
            .ellipses()
            .map(|e| {
                format!(
                    "{} {}×{} m (holds {:.1} %, normal {:.1} %)",
                    e.label,
                    fmt_sig(e.semi_major_m),
                    fmt_sig(e.semi_minor_m),
                    100.0 * e.containment(),
                    100.0 * e.probability
                )
            })
            .collect();
        format!(
            "Landing dispersion ({} runs): mean {}; σ east {} m, σ north {} m, \
             correlation {rho:+.3}; major axis at {:.1}° from north; ellipses (semi-axes) {}; \
             CEP50 {} m, CEP95 {} m; farthest: run {} at {} m from the mean.",
            self.n,
            lat_lon_text(lat, lon),
            fmt_sig(se),
            fmt_sig(sn),
            self.orientation_deg,
            ellipses.join(", "),
            fmt_sig(self.cep50_m),
            fmt_sig(self.cep95_m),
            self.farthest.0,
            fmt_sig(self.farthest.1)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi_square_two_dof_closed_forms() {
        // 1σ, 2σ, 3σ of a bivariate normal: 39.35 %, 86.47 %, 98.89 % (1 − e^(−k²/2)).
        let p: Vec<f64> = SIGMA_LEVELS.iter().map(|&k| probability_of_k(k)).collect();
        assert!((p[0] - 0.393_469_340_287_366_6).abs() < 1e-15);
        assert!((p[1] - 0.864_664_716_763_387_3).abs() < 1e-15);
        assert!((p[2] - 0.988_891_003_461_758_5).abs() < 1e-15);
        // χ²₂ quantiles: 95 % → 5.991464547, 99 % → 9.210340372 (tables).
        assert!((k_of_probability(0.95).powi(2) - 5.991_464_547_107_979).abs() < 1e-12);
        assert!((k_of_probability(0.99).powi(2) - 9.210_340_371_976_182).abs() < 1e-12);
        for p in [0.01, 0.5, 0.9999] {
            assert!((probability_of_k(k_of_probability(p)) - p).abs() < 1e-14);
        }
        assert_eq!(percent_label(0.95), "95 %");
        assert_eq!(percent_label(0.999), "99.9 %");
    }

    #[test]
    fn outline_is_counter_clockwise_and_closed() {
        let plane = TangentPlane::new(Ellipsoid::WGS84, Geodetic::from_degrees(10.0, 179.99, 0.0));
        let e = Ellipse {
            label: "1σ".into(),
            k: 1.0,
            probability: probability_of_k(1.0),
            semi_major_m: 5000.0,
            semi_minor_m: 2000.0,
            orientation_deg: 30.0,
            inside: 0,
            n: 0,
            wilson: (0.0, 1.0),
        };
        let ring = e.outline(&plane);
        assert_eq!(ring.len(), OUTLINE_VERTICES + 1);
        assert_eq!(ring[0], ring[OUTLINE_VERTICES]);
        // Shoelace area in (lon, lat): positive for counter-clockwise. The ring crosses the
        // antimeridian and stays one ring (unwrapped).
        let area: f64 = ring
            .windows(2)
            .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
            .sum::<f64>()
            / 2.0;
        assert!(area > 0.0, "{area}");
        let span = ring.iter().map(|p| p[0]).fold(f64::MIN, f64::max)
            - ring.iter().map(|p| p[0]).fold(f64::MAX, f64::min);
        assert!(span < 1.0, "{span}");
        // Area of the ellipse π a b against the ring's, converted with the local scales.
        // Local scales at 10°: meridian radius M and prime-vertical radius N cos φ.
        let lat = 10f64.to_radians();
        let e2 = Ellipsoid::WGS84.eccentricity_squared();
        let w2 = 1.0 - e2 * lat.sin().powi(2);
        let a = Ellipsoid::WGS84.semi_major_axis_m;
        let m_per_deg_lat = a * (1.0 - e2) / w2.powf(1.5) * 1f64.to_radians();
        let m_per_deg_lon = a / w2.sqrt() * lat.cos() * 1f64.to_radians();
        let area_m2 = area * m_per_deg_lat * m_per_deg_lon;
        let truth = std::f64::consts::PI * 5000.0 * 2000.0;
        // A 72-gon inscribed in the ellipse has area (72/2π) sin(2π/72) of it: −0.127 %.
        let inscribed = truth * 72.0 / std::f64::consts::TAU * (std::f64::consts::TAU / 72.0).sin();
        assert!(
            (area_m2 / inscribed - 1.0).abs() < 2e-3,
            "{area_m2} vs {inscribed}"
        );
    }
}
