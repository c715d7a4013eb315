//! ParSim's 3DOF point mass against NASA's check-cases 6 and 7 (NASA/TM-2015-218675: a sphere
//! with drag over the rotating WGS-84 Earth with J2 gravity and US76, in still air and in a
//! steady 20 ft/s westerly), data from `EDL_NESC_DIR` (see refdata/nesc/README.md). The case
//! files are `validation/cases/nesc_06_parsim.ron` and `nesc_07_parsim.ron`, the same inputs as
//! TumSim's `nesc_06.ron`/`nesc_07.ron`: the sphere's only aerodynamic force is drag along the
//! air-relative velocity, so its attitude does not enter and a point mass flies the same
//! trajectory.
//!
//! Gate (issue 13, as TumSim's rows): at every 0.1 s of the reference's 0–30 s, altitude and
//! position within 5 mm of SIM 5. The position difference is the difference of the two ECEF
//! positions (from geodetic latitude, longitude and altitude on WGS-84) resolved in the local
//! north and east axes of edl's point. ParSim runs on to the ground; its rows after 30 s have no
//! reference and are not compared. The integration error is measured as the difference to a
//! run at 10× looser tolerances (rtol 1e-12 against the file's 1e-13) and must be far below
//! the gate (0.1 mm). Missing data: skipped locally, a failure under `CI` (the shared helper of
//! edl-tumsim's NESC tests). Run with `--nocapture` for the measured errors.

mod common;
#[path = "../../edl-tumsim/tests/common/mod.rs"]
mod nesc_data;

use edl_core::geodesy::{Ellipsoid, Geodetic};
use nalgebra::Vector3;
use nesc_data::{FT, SimData, nesc_dir, read_sim};

/// The reference's span and grid: 0–30 s every 0.1 s.
const TENTHS: std::ops::RangeInclusive<i64> = 0..=300;

/// One row of a trajectory: time, latitude, longitude (deg), altitude (m).
#[derive(Clone, Copy, Debug)]
struct Row {
    t: f64,
    lat_deg: f64,
    lon_deg: f64,
    alt_m: f64,
}

fn ecef(r: &Row) -> Vector3<f64> {
    Ellipsoid::WGS84.geodetic_to_ecef(&Geodetic {
        latitude_rad: r.lat_deg.to_radians(),
        longitude_rad: r.lon_deg.to_radians(),
        height_m: r.alt_m,
    })
}

/// (|Δ altitude|, |Δ north|, |Δ east|) of `b` from `a`, resolved at `a`.
fn differences(a: &Row, b: &Row) -> [f64; 3] {
    let c = Ellipsoid::WGS84.ned_to_ecef(a.lat_deg.to_radians(), a.lon_deg.to_radians());
    let d = c.transpose() * (ecef(b) - ecef(a));
    [(a.alt_m - b.alt_m).abs(), d.x.abs(), d.y.abs()]
}

/// ParSim's rows on the 0.1 s grid of 0–30 s, keyed by tenths of a second.
fn parsim_rows(case: &edl_parsim::ParSimCase) -> Vec<(i64, Row)> {
    let out = edl_parsim::run(case).unwrap_or_else(|e| panic!("{e}"));
    let col = |name: &str| {
        out.series(name)
            .unwrap_or_else(|| panic!("ParSim has no column `{name}`"))
    };
    let (t, lat, lon, alt) = (
        col("time_s"),
        col("latitude_deg"),
        col("longitude_deg"),
        col("altitude_m"),
    );
    let mut rows: Vec<(i64, Row)> = Vec::new();
    for i in 0..t.len() {
        let tenth = (t[i] * 10.0).round() as i64;
        let on_grid = ((tenth as f64) * 0.1 - t[i]).abs() < 1e-9;
        if on_grid && TENTHS.contains(&tenth) && rows.last().is_none_or(|(k, _)| *k < tenth) {
            rows.push((
                tenth,
                Row {
                    t: t[i],
                    lat_deg: lat[i],
                    lon_deg: lon[i],
                    alt_m: alt[i],
                },
            ));
        }
    }
    rows
}

fn sim_row(sim: &SimData, tenth: i64) -> Option<Row> {
    Some(Row {
        t: tenth as f64 * 0.1,
        lat_deg: sim.get(tenth, "latitude_deg")?,
        lon_deg: sim.get(tenth, "longitude_deg")?,
        alt_m: sim.get(tenth, "altitudeMsl_ft")? * FT,
    })
}

/// The worst (altitude, north, east) differences of `rows` from `sim`, and how many times matched.
fn worst(rows: &[(i64, Row)], sim: &SimData) -> ([f64; 3], usize) {
    let mut w = [0.0_f64; 3];
    let mut n = 0;
    for (tenth, ours) in rows {
        let Some(theirs) = sim_row(sim, *tenth) else {
            continue;
        };
        assert!((ours.t - theirs.t).abs() < 1e-9);
        n += 1;
        for (k, d) in differences(ours, &theirs).into_iter().enumerate() {
            w[k] = w[k].max(if d.is_nan() { f64::INFINITY } else { d });
        }
    }
    (w, n)
}

fn check(case_number: u32, test: &str) {
    let Some(dir) = nesc_dir(test) else {
        return;
    };
    let path = common::root().join(format!("validation/cases/nesc_{case_number:02}_parsim.ron"));
    let case = edl_parsim::ParSimCase::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
    let rows = parsim_rows(&case);
    assert_eq!(
        rows.len(),
        301,
        "case {case_number}: a row every 0.1 s over 0–30 s"
    );

    for sim in [4, 5] {
        let (w, n) = worst(&rows, &read_sim(&dir, case_number, sim));
        println!(
            "NESC case {case_number} (ParSim) vs SIM {sim} ({n} times): altitude {:.3e} m, north {:.3e} m, east {:.3e} m",
            w[0], w[1], w[2]
        );
        assert_eq!(
            n, 301,
            "case {case_number}: SIM {sim} has every 0.1 s sample"
        );
        if sim == 5 {
            for (name, d) in ["altitude", "north position", "east position"]
                .iter()
                .zip(w)
            {
                assert!(d < 5e-3, "case {case_number}: {name} {d} m from SIM 5");
            }
        }
    }

    // The integration error: the file's tolerances against ten times looser ones.
    let mut loose = case.clone();
    loose.integration.rtol *= 10.0;
    loose.integration.atol *= 10.0;
    let other = parsim_rows(&loose);
    assert_eq!(other.len(), rows.len());
    let mut e = [0.0_f64; 3];
    for ((_, a), (_, b)) in rows.iter().zip(&other) {
        for (k, d) in differences(a, b).into_iter().enumerate() {
            e[k] = e[k].max(d);
        }
    }
    println!(
        "NESC case {case_number} (ParSim): rtol {:e} against {:e}: altitude {:.3e} m, north {:.3e} m, east {:.3e} m",
        case.integration.rtol, loose.integration.rtol, e[0], e[1], e[2]
    );
    assert!(
        e.iter().all(|d| *d < 1e-4),
        "case {case_number}: integration error {e:?} m is not far below the 5 mm gate"
    );
}

#[test]
fn case_06_sphere_with_drag() {
    check(6, "nesc_parsim::case_06_sphere_with_drag");
}

#[test]
fn case_07_sphere_in_steady_wind() {
    check(7, "nesc_parsim::case_07_sphere_in_steady_wind");
}
