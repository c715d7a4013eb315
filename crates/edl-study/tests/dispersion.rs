//! Validation of the landing dispersion statistics and zone probabilities against known
//! distributions (issue 16).
//!
//! Samples come from SplitMix64 (a fixed seed; independent of the study's generator) through
//! Box–Muller; the points are drawn in metres in the tangent plane at a known centre and mapped
//! to latitude/longitude with the direct geodesic, so the fit also exercises the projection
//! both ways. Every tolerance below is derived from the sampling distribution of the estimate
//! (stated at each assertion); with a fixed seed each test is deterministic.

use edl_core::geodesy::{Ellipsoid, Geodetic};
use edl_core::tangent_plane::TangentPlane;
use edl_study::dispersion::{Dispersion, LandingPoint};
use edl_study::landing::LandingAnalysis;
use edl_study::metrics::Metric;
use edl_study::study::{Outcome, RunRecord};
use edl_study::study_geo::StudyGeo;
use edl_study::table::ResultTable;
use edl_study::zones::{Zone, ZoneGeometry, Zones};

struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Two independent standard normals (Box–Muller).
    fn normals(&mut self) -> (f64, f64) {
        let (u, v) = (self.unit(), self.unit());
        let r = (-2.0 * u.ln()).sqrt();
        let t = std::f64::consts::TAU * v;
        (r * t.cos(), r * t.sin())
    }
}

const CENTRE: (f64, f64) = (36.56, -7.39);

/// n points of N(0, Σ) in the plane at CENTRE: σ_major along azimuth θ, σ_minor across.
fn sample(
    n: usize,
    sigma_major: f64,
    sigma_minor: f64,
    theta_deg: f64,
    seed: u64,
) -> Vec<LandingPoint> {
    let plane = TangentPlane::new(
        Ellipsoid::WGS84,
        Geodetic::from_degrees(CENTRE.0, CENTRE.1, 0.0),
    );
    let th = theta_deg.to_radians();
    let (ue, un) = (th.sin(), th.cos());
    let mut rng = SplitMix(seed);
    (0..n)
        .map(|run| {
            let (z1, z2) = rng.normals();
            let (a, b) = (sigma_major * z1, sigma_minor * z2);
            let (e, nn) = (a * ue - b * un, a * un + b * ue);
            let g = plane.geodetic(e, nn);
            LandingPoint {
                run,
                latitude_deg: g.latitude_rad.to_degrees(),
                longitude_deg: g.longitude_rad.to_degrees(),
            }
        })
        .collect()
}

#[test]
fn rotated_anisotropic_normal_is_recovered_within_its_sampling_error() {
    // Truth: σ₁ = 3000 m along azimuth 30°, σ₂ = 1000 m across; n = 100 000.
    let (s1, s2, theta, n) = (3000.0_f64, 1000.0_f64, 30.0_f64, 100_000usize);
    let pts = sample(n, s1, s2, theta, 16);
    let d = Dispersion::compute(&pts, Ellipsoid::WGS84, &[0.5, 0.95, 0.99]).unwrap();
    let nf = n as f64;

    // Centre: the mean's error e has covariance Σ/n, so n eᵀΣ⁻¹e ~ χ²₂; P(χ²₂ > 18.4) = 1e-4.
    let truth = TangentPlane::new(
        Ellipsoid::WGS84,
        Geodetic::from_degrees(CENTRE.0, CENTRE.1, 0.0),
    );
    let (de, dn) = truth.east_north(&d.plane.origin);
    let th = theta.to_radians();
    let along = de * th.sin() + dn * th.cos();
    let across = -de * th.cos() + dn * th.sin();
    let m2 = nf * (along * along / (s1 * s1) + across * across / (s2 * s2));
    assert!(
        m2 < 18.4,
        "centre off by ({de:.2}, {dn:.2}) m: n·Mahalanobis² = {m2:.2}"
    );
    assert!(de.hypot(dn) < 4.3 * s1 / nf.sqrt(), "{de} {dn}");

    // Axes: the sample standard deviation along a principal axis has standard error σ/√(2n)
    // (normal data); 5 standard errors: 47 m on 3000 m, 16 m on 1000 m.
    let (a1, a2) = (d.eigenvalues[0].sqrt(), d.eigenvalues[1].sqrt());
    assert!((a1 - s1).abs() < 5.0 * s1 / (2.0 * nf).sqrt(), "σ₁ = {a1}");
    assert!((a2 - s2).abs() < 5.0 * s2 / (2.0 * nf).sqrt(), "σ₂ = {a2}");
    let one = &d.sigma_ellipses[0];
    assert_eq!((one.semi_major_m, one.semi_minor_m), (a1, a2));

    // Orientation: the principal angle's standard error is √(λ₁λ₂/(n(λ₁ − λ₂)²)) rad
    // (3/8/√n rad = 0.068°); 5 standard errors: 0.34°.
    let se = (s1 * s1 * s2 * s2 / (nf * (s1 * s1 - s2 * s2).powi(2)))
        .sqrt()
        .to_degrees();
    assert!(
        (d.orientation_deg - theta).abs() < 5.0 * se,
        "azimuth {} (se {se})",
        d.orientation_deg
    );

    // Containment: each ellipse's normal probability lies in the 95 % Wilson interval of its
    // empirical containment (the fitted ellipse moves the count by O(1/√n) of itself, well
    // inside the interval's half-width ≈ 1.96 √(p(1 − p)/n)).
    for e in d.ellipses() {
        let (lo, hi) = e.wilson;
        assert!(
            lo <= e.probability && e.probability <= hi,
            "{}: containment {} [{lo}, {hi}] misses {}",
            e.label,
            e.containment(),
            e.probability
        );
        assert_eq!(e.n, n);
    }
    let labels: Vec<&str> = d.ellipses().map(|e| e.label.as_str()).collect();
    assert_eq!(labels, ["1σ", "2σ", "3σ", "50 %", "95 %", "99 %"]);
    // 95 % ellipse: k² = χ²₂(0.95) = 5.991, semi-major √5.991 σ₁.
    assert!((d.probability_ellipses[1].semi_major_m / a1 - 5.991_464_547f64.sqrt()).abs() < 1e-9);

    // CEP50 of this normal: the median of √(x² + y²) with σ₁ = 3σ₂. Its value from the
    // closed form is not elementary; check it against the sample itself, computed directly.
    let mut r: Vec<f64> = d.offsets.iter().map(|(e, n)| e.hypot(*n)).collect();
    r.sort_by(f64::total_cmp);
    assert!((d.cep50_m - 0.5 * (r[49_999] + r[50_000])).abs() < 1e-9);
    assert!((d.cep95_m - (r[94_999] + 0.05 * (r[95_000] - r[94_999]))).abs() < 1e-6);
    assert_eq!(d.farthest.1, r[n - 1]);
}

fn table_of(points: &[LandingPoint]) -> ResultTable {
    let rec = |index: usize, p: &LandingPoint| RunRecord {
        index,
        inputs: vec![],
        outcome: Outcome::Ok(vec![
            Metric {
                name: "landing.latitude_deg".into(),
                value: p.latitude_deg,
                is_check: false,
            },
            Metric {
                name: "landing.longitude_deg".into(),
                value: p.longitude_deg,
                is_check: false,
            },
        ]),
        warnings: 0,
    };
    let nominal = rec(0, &points[0]);
    let records: Vec<RunRecord> = points.iter().enumerate().map(|(i, p)| rec(i, p)).collect();
    ResultTable::build(vec![], &nominal, &records)
}

#[test]
fn circular_zone_outside_probability_matches_the_rayleigh_tail() {
    // Isotropic normal, σ = 1000 m, centred on the circle: the distance is Rayleigh, and
    // P(outside radius R) = exp(−R²/(2σ²)). R = 1500 m: exp(−1.125) = 0.324652.
    let (sigma, r, n) = (1000.0_f64, 1500.0_f64, 100_000usize);
    let pts = sample(n, sigma, sigma, 0.0, 7);
    let geo = StudyGeo {
        zones: Zones {
            recovery: Some(Zone {
                name: "circle".into(),
                geometry: ZoneGeometry::Circle {
                    latitude_deg: CENTRE.0,
                    longitude_deg: CENTRE.1,
                    radius_m: r,
                },
            }),
            keep_out: vec![Zone {
                name: "inner".into(),
                geometry: ZoneGeometry::Circle {
                    latitude_deg: CENTRE.0,
                    longitude_deg: CENTRE.1,
                    radius_m: 500.0,
                },
            }],
        },
        ..StudyGeo::default()
    };
    let la = LandingAnalysis::compute(&table_of(&pts), &geo, &[0.5]).unwrap();
    let truth = (-r * r / (2.0 * sigma * sigma)).exp();
    let z = &la.zones[0];
    assert!(z.recovery && z.n == n);
    // The count is binomial(n, p): 4 standard deviations √(p(1 − p)/n) = 0.0059.
    let sd = (truth * (1.0 - truth) / n as f64).sqrt();
    assert!(
        (z.probability() - truth).abs() < 4.0 * sd,
        "{} vs {truth}",
        z.probability()
    );
    assert!(
        z.wilson.0 <= truth && truth <= z.wilson.1,
        "{:?} misses {truth}",
        z.wilson
    );
    assert_eq!(z.runs.len(), z.count);
    // P(inside 500 m) = 1 − exp(−0.125) = 0.117503.
    let inner = &la.zones[1];
    let p_in = -(-0.125f64).exp_m1();
    let sd = (p_in * (1.0 - p_in) / n as f64).sqrt();
    assert!(
        !inner.recovery && (inner.probability() - p_in).abs() < 4.0 * sd,
        "{}",
        inner.probability()
    );
    // Row flags agree with the counts.
    assert_eq!(
        la.row_zones
            .iter()
            .filter(|r| r.landed && !r.in_recovery)
            .count(),
        z.count
    );
    assert_eq!(
        la.row_zones.iter().filter(|r| r.in_keep_out).count(),
        inner.count
    );
}

#[test]
fn too_few_or_degenerate_points() {
    let p = |run, lat, lon| LandingPoint {
        run,
        latitude_deg: lat,
        longitude_deg: lon,
    };
    assert!(
        Dispersion::compute(
            &[p(0, 1.0, 1.0), p(1, 1.0, 1.001)],
            Ellipsoid::WGS84,
            &[0.5]
        )
        .is_none()
    );
    // Identical points: zero spread, everything inside every ellipse, no NaN.
    let same = vec![p(0, 10.0, 20.0); 5];
    let d = Dispersion::compute(&same, Ellipsoid::WGS84, &[0.5]).unwrap();
    assert!(d.eigenvalues[0] < 1e-12 && d.cep95_m < 1e-6);
    assert!(
        d.ellipses()
            .all(|e| e.inside == 5 && e.semi_major_m.is_finite())
    );
    // Points across the antimeridian: the mean lies at ±180°, not at 0°.
    let across = vec![
        p(0, 0.0, 179.99),
        p(1, 0.0, -179.99),
        p(2, 0.01, 180.0),
        p(3, -0.01, -180.0),
    ];
    let d = Dispersion::compute(&across, Ellipsoid::WGS84, &[0.5]).unwrap();
    assert!(d.plane.origin.longitude_rad.to_degrees().abs() > 179.99);
    assert!(d.cep95_m < 1200.0, "{}", d.cep95_m);
}
