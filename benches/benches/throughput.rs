//! Throughput on the machine's 2 cores (issue 19): ensembles of independent integrations spread
//! over rayon pools of 1 and 2 threads (each configuration its own `ThreadPool`), in
//! integrations per second, and the 2-thread scaling (2-thread rate / 1-thread rate; target
//! ≥ 1.9×).
//!
//! Ensembles:
//! - `arenstorf_dopri5_10k`, `arenstorf_dop853_10k`: 10 000 Arenstorf orbits (one period,
//!   rtol = atol = 1e-10; the adapters of `integrators.rs`, included as a module);
//! - `parsim_10k`: 10 000 ParSim runs of `examples/stratos3_alpha0.ron` with their summary and
//!   trajectory rows, no file output (`edl_parsim::run`, as `benches/parsim.rs` times one);
//! - `tumsim_1k`: 1000 TumSim runs of `examples/stratos3_tumsim.ron` (apogee to ground);
//! - `study_wind_mc10k`: the 10 000-run wind Monte Carlo `examples/stratos3_wind_montecarlo.ron`
//!   in memory (`edl_study::in_memory::run_study_in_memory`: the nominal run, the runs, the
//!   result table and the analysis, no file written), the study's own `threads` option.
//!
//! Before the criterion samples, one pass of every ensemble on each pool prints its wall time,
//! its CPU time (user + system of the process, /proc/self/stat, 10 ms ticks), the rate and the
//! scaling: on a machine shared with other jobs the wall-clock scaling says more about the load
//! than about the code, which the CPU time shows. Run with
//! `cargo bench -p edl-benches --bench throughput`.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use edl_benches::cpu_seconds;
use rayon::prelude::*;

#[path = "integrators.rs"]
#[allow(dead_code)]
mod integrators;

/// The tolerance of the Arenstorf ensembles.
const ARENSTORF_TOL: f64 = 1e-10;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples")
}

fn pool(threads: usize) -> rayon::ThreadPool {
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

/// An ensemble: `count` independent integrations, run by `run_on(threads)`.
struct Ensemble {
    name: &'static str,
    count: usize,
    run_on: Box<dyn Fn(usize) -> f64>,
}

/// `count` calls of `job` on its own pool of `threads` threads; the sum of their results.
fn spread(threads: usize, count: usize, job: impl Fn() -> f64 + Sync) -> f64 {
    pool(threads).install(|| (0..count).into_par_iter().map(|_| job()).sum())
}

/// 10 000 Arenstorf orbits with `runner` (an adapter of `integrators.rs`).
fn arenstorf(name: &'static str, runner: integrators::Runner) -> Ensemble {
    Ensemble {
        name,
        count: 10_000,
        run_on: Box::new(move |threads| {
            spread(threads, 10_000, || runner(black_box(ARENSTORF_TOL)).3)
        }),
    }
}

fn ensembles() -> Vec<Ensemble> {
    edl_atmos::Us76::warm_up();
    let edl_runners: Vec<integrators::Runner> = integrators::runners()
        .into_iter()
        .filter(|(name, _)| name.starts_with("edl "))
        .map(|(_, r)| r)
        .collect();
    let (dopri5, dop853) = (edl_runners[0], edl_runners[1]);
    let parsim = match edl_parsim::ParSimCase::from_path(&examples().join("stratos3_alpha0.ron")) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    let tumsim = match edl_tumsim::TumSimCase::from_path(&examples().join("stratos3_tumsim.ron")) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    let study = match edl_study::load_study(&examples().join("stratos3_wind_montecarlo.ron")) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let study_runs = study.len();
    vec![
        arenstorf("arenstorf_dopri5_10k", dopri5),
        arenstorf("arenstorf_dop853_10k", dop853),
        Ensemble {
            name: "parsim_10k",
            count: 10_000,
            run_on: Box::new(move |threads| {
                spread(threads, 10_000, || {
                    edl_parsim::run(black_box(&parsim))
                        .map_or(f64::NAN, |o| o.summary().landing.speed_m_s)
                })
            }),
        },
        Ensemble {
            name: "tumsim_1k",
            count: 1000,
            run_on: Box::new(move |threads| {
                spread(threads, 1000, || {
                    edl_tumsim::run(black_box(&tumsim))
                        .map_or(f64::NAN, |o| o.samples().len() as f64)
                })
            }),
        },
        Ensemble {
            name: "study_wind_mc10k",
            count: study_runs,
            run_on: Box::new(move |threads| {
                let options = edl_study::RunOptions {
                    threads: Some(threads),
                    runs: None,
                    ..edl_study::RunOptions::default()
                };
                match edl_study::in_memory::run_study_in_memory(&study, &options, None, None) {
                    Ok(data) => data.table.len() as f64,
                    Err(e) => panic!("{e}"),
                }
            }),
        },
    ]
}

fn throughput(c: &mut Criterion) {
    let all = ensembles();
    println!("\nthroughput: one pass of each ensemble per pool (wall, CPU, rate, scaling)");
    for e in &all {
        let mut rate = [0.0; 2];
        for (k, threads) in [1, 2].into_iter().enumerate() {
            let (c0, t0) = (cpu_seconds(), Instant::now());
            black_box((e.run_on)(threads));
            let (wall, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
            rate[k] = e.count as f64 / wall;
            println!(
                "{:<22} {threads} thread(s): wall {wall:.3} s, CPU {cpu:.2} s, {:.0} per second",
                e.name, rate[k]
            );
        }
        println!("{:<22} 2-thread scaling {:.2}×", e.name, rate[1] / rate[0]);
    }
    let mut group = c.benchmark_group("throughput");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(100));
    group.measurement_time(Duration::from_secs(1));
    for e in &all {
        for threads in [1, 2] {
            group.bench_function(format!("{}_threads_{threads}", e.name), |b| {
                b.iter(|| (e.run_on)(threads))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, throughput);
criterion_main!(benches);
