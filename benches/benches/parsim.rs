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
//!
//! Target (issue 14): the Stratos III α = 0 run with both canopies on elastic lines
//! (examples/stratos3_elastic.ron: pack ejection, line stretch, snatch, the two-mass phases by
//! Bdf until 2 s after each full open) with its summary ≤ 3 ms (`stratos3_elastic_run`, beside
//! `stratos3_alpha0_run`, the instantaneous model; `_summary_only` without the trajectory).
//!
//! Floors (issue 19): beside each run, `<run>_rhs_floor` times [`RhsFloor::chain`], a chain of
//! as many dependent right-hand-side evaluations as the run makes, along the run's own
//! trajectory (each evaluation at a recorded state of the run, with that phase's model, its
//! input formed from the previous evaluation's output). Target: the α = 0 run ≤ 1.4× its floor.
//! Before the samples the bench prints each run's evaluations and a rough ratio run / floor
//! (best of 5 rounds of 100 of each, wall clock, whatever the load of the moment).
//! `<run>_integrator_floor` times [`RhsFloor::integrate_phases`]: the run's phases integrated
//! by Dopri5 with the run's options and nothing else (no events, no recorder, no rows): what
//! the integration costs before anything is reported.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use edl_parsim::{ParSimCase, RhsFloor, run, run_in, run_summary_in};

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

fn floor_of<'a>(case: &'a ParSimCase, dir: &std::path::Path) -> RhsFloor<'a> {
    match RhsFloor::new(case, Some(dir)) {
        Ok(f) => f,
        Err(e) => panic!("{e}"),
    }
}

/// Best of 5 rounds of 100 calls of `f` \[s per call\].
fn best_time(mut f: impl FnMut() -> f64) -> f64 {
    (0..5)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..100 {
                black_box(f());
            }
            t0.elapsed().as_secs_f64() / 100.0
        })
        .fold(f64::INFINITY, f64::min)
}

/// Times `name`'s run and its floor: the criterion benchmarks, after a printed rough ratio.
fn run_and_floor(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    case: &ParSimCase,
    dir: &std::path::Path,
) {
    let floor = floor_of(case, dir);
    let n = floor.rhs_evaluations();
    let one_run = || match run_in(black_box(case), Some(dir)) {
        Ok(o) => o.summary().landing.drift_m,
        Err(_) => f64::NAN,
    };
    let integrate = || floor.integrate_phases().map_or(f64::NAN, |(_, y)| y[3]);
    let (t_run, t_floor, t_integrator) = (
        best_time(one_run),
        best_time(|| floor.chain(black_box(n))[3]),
        best_time(integrate),
    );
    println!(
        "{name}: {n} RHS; run {:.1} µs, floor {:.1} µs ({:.1} ns an evaluation), \
         integrator floor {:.1} µs; run / floor = {:.2}, integrator floor / floor = {:.2}",
        t_run * 1e6,
        t_floor * 1e6,
        t_floor * 1e9 / n as f64,
        t_integrator * 1e6,
        t_run / t_floor,
        t_integrator / t_floor
    );
    group.bench_function(name, |b| b.iter(one_run));
    group.bench_function(format!("{name}_summary_only"), |b| {
        b.iter(|| match run_summary_in(black_box(case), Some(dir)) {
            Ok(s) => s.landing.drift_m,
            Err(_) => f64::NAN,
        })
    });
    group.bench_function(format!("{name}_rhs_floor"), |b| {
        b.iter(|| floor.chain(black_box(n)))
    });
    group.bench_function(format!("{name}_integrator_floor"), |b| b.iter(integrate));
}

fn stratos3(c: &mut Criterion) {
    edl_atmos::Us76::warm_up();
    let case = parsed(&case_path());
    let mut group = c.benchmark_group("parsim");
    run_and_floor(&mut group, "stratos3_alpha0_run", &case, &examples());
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
        run_and_floor(&mut group, name, case, &dir);
    }
    group.finish();
}

fn stratos3_elastic(c: &mut Criterion) {
    edl_atmos::Us76::warm_up();
    let case = parsed(&examples().join("stratos3_elastic.ron"));
    let dir = examples();
    let mut group = c.benchmark_group("parsim");
    group.bench_function("stratos3_elastic_run", |b| {
        b.iter(|| match run_in(black_box(&case), Some(&dir)) {
            Ok(o) => o.summary().landing.drift_m,
            Err(_) => f64::NAN,
        })
    });
    group.bench_function("stratos3_elastic_run_summary_only", |b| {
        b.iter(|| match run_summary_in(black_box(&case), Some(&dir)) {
            Ok(s) => s.landing.drift_m,
            Err(_) => f64::NAN,
        })
    });
    group.finish();
}

criterion_group!(benches, stratos3, stratos3_wind, stratos3_elastic);
criterion_main!(benches);
