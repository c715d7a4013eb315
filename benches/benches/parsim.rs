//! Speed of one ParSim run.
//!
//! Target (issue 4): one Stratos III α = 0 run (examples/stratos3_alpha0.ron: release at 100 km,
//! drogue, main, landing after about 318 s) including its summary, without file output,
//! ≤ 0.5 ms on one core. The run records the full trajectory (every 0.1 s plus the events,
//! about 3200 rows) and searches the maxima on the dense output, as `edl run` does. The case is
//! parsed and validated once, outside the timing; the second benchmark includes the parsing.
//!
//! Targets (issue 13): the same run in a sounding wind (examples/stratos3_wind.ron: Stratos III
//! over El Arenosillo in the UWyo sounding examples/soundings/el_arenosillo.txt, read at each
//! run as `edl run` does) ≤ 0.5 ms on the non-rotating sphere (`stratos3_wind_sphere_run`: the
//! example with `earth: (model: Spherical)`) and ≤ 0.7 ms on the rotating WGS-84 Earth with J2
//! (`stratos3_wind_wgs84_run`: the example as it is).

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use edl_parsim::{ParSimCase, run, run_in};

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples")
}

fn case_path() -> PathBuf {
    examples().join("stratos3_alpha0.ron")
}

fn parsed(path: &std::path::Path) -> ParSimCase {
    match ParSimCase::from_path(path) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

fn stratos3(c: &mut Criterion) {
    edl_atmos::Us76::warm_up();
    let case = parsed(&case_path());
    let mut group = c.benchmark_group("parsim");
    group.bench_function("stratos3_alpha0_run", |b| {
        b.iter(|| {
            let out = run(black_box(&case));
            match out {
                Ok(o) => black_box(o.summary().landing.speed_m_s),
                Err(_) => f64::NAN,
            }
        })
    });
    let text = std::fs::read_to_string(case_path()).unwrap_or_default();
    group.bench_function("stratos3_alpha0_parse_and_run", |b| {
        b.iter(
            || match ParSimCase::from_ron_str(black_box(&text), "stratos3_alpha0.ron") {
                Ok(case) => run(&case).map_or(f64::NAN, |o| o.summary().landing.speed_m_s),
                Err(_) => f64::NAN,
            },
        )
    });
    group.finish();
}

fn stratos3_wind(c: &mut Criterion) {
    edl_atmos::Us76::warm_up();
    let wgs84 = parsed(&examples().join("stratos3_wind.ron"));
    let mut sphere = wgs84.clone();
    sphere.earth.model = edl_parsim::EarthModel::Spherical;
    let dir = examples();
    let mut group = c.benchmark_group("parsim");
    for (name, case) in [
        ("stratos3_wind_sphere_run", &sphere),
        ("stratos3_wind_wgs84_run", &wgs84),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| match run_in(black_box(case), Some(&dir)) {
                Ok(o) => black_box(o.summary().landing.drift_m),
                Err(_) => f64::NAN,
            })
        });
    }
    group.finish();
}

criterion_group!(benches, stratos3, stratos3_wind);
criterion_main!(benches);
