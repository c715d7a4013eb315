//! Speed of the study machinery: the 10 000-run Stratos III Monte Carlo.
//!
//! Targets (issue 6): examples/stratos3_montecarlo.ron (10 000 ParSim runs plus the nominal,
//! with every output file: runs.csv, statistics, sensitivity, summary.md, SVG plots) ≤ 3 s
//! wall on 2 cores; parallel efficiency t₁ / (2 t₂) ≥ 90 %; the study machinery (parameter
//! overrides, case deserialisation and validation, metric collection, statistics, outputs)
//! ≤ 10 % of the run time.
//!
//! Target (issue 13): examples/stratos3_wind_montecarlo.ron (the same dispersions plus the wind's
//! speed factor, rotation and one of three soundings per run, over the rotating WGS-84 Earth)
//! ≤ 3 s wall on 2 cores: `mc10k_wind_threads_2`; `mc10k_wind_sphere_threads_2` is the same
//! study on the paper's non-rotating sphere (the Earth model of the paper's cases).
//!
//! Benchmarks:
//! - `mc10k_threads_1`, `mc10k_threads_2`: the whole study on a rayon pool of 1 and 2 threads.
//! - `mc10k_machinery_threads_1`: the same study, with the simulator replaced by one that
//!   deserialises and validates each overridden case exactly as ParSim's adapter does, then
//!   returns the nominal run's summary instead of integrating: everything but the physics.
//!   machinery share = this / `mc10k_threads_1`.
//!
//! Before the criterion samples, each configuration runs once and its wall time and the
//! process's CPU time (user + system, from /proc/self/stat, Linux only) are printed: on a
//! machine shared with other work the CPU time is the steadier measure of the work done.

use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use edl_benches::cpu_seconds;
use edl_study::serde_json::Value;
use edl_study::sim::{RunFailure, Simulator, TypedSim};
use edl_study::{RunOptions, Study, load_study, run_study};

fn study_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/stratos3_montecarlo.ron")
}

fn wind_study_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/stratos3_wind_montecarlo.ron")
}

/// ParSim's adapter for the checks, the nominal summary for the result.
#[derive(Debug)]
struct CachedSummary {
    inner: TypedSim<edl_parsim::ParSimCase>,
    summary: Value,
}

impl Simulator for CachedSummary {
    fn name(&self) -> &'static str {
        "parsim"
    }
    fn check(&self, case: &Value) -> Result<(), RunFailure> {
        self.inner.check(case)
    }
    fn run(&self, case: &Value) -> Result<Value, RunFailure> {
        self.inner.check(case)?;
        Ok(self.summary.clone())
    }
}

fn out_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("edl-bench-study-{}-{name}", std::process::id()))
}

fn run(study: &Study, threads: usize, dir: &std::path::Path) -> usize {
    match run_study(
        study,
        dir,
        &RunOptions {
            threads: Some(threads),
            runs: None,
            ..RunOptions::default()
        },
        None,
    ) {
        Ok(outcome) => outcome.table.len(),
        Err(e) => panic!("{e}"),
    }
}

fn timed(label: &str, f: impl FnOnce() -> usize) -> (f64, f64) {
    let (c0, t0) = (cpu_seconds(), std::time::Instant::now());
    black_box(f());
    let (wall, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
    println!("{label}: wall {wall:.3} s, CPU {cpu:.2} s");
    (wall, cpu)
}

fn monte_carlo(c: &mut Criterion) {
    edl_atmos::Us76::warm_up();
    let study = match load_study(&study_path()) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let nominal_case: edl_parsim::ParSimCase =
        match edl_study::serde_json::from_value(study.base().clone()) {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        };
    let summary = match edl_parsim::run(&nominal_case) {
        Ok(out) => edl_study::serde_json::to_value(out.summary()).unwrap_or_default(),
        Err(e) => panic!("{e}"),
    };
    let cached = CachedSummary {
        inner: edl_study::sim::parsim(),
        summary,
    };
    let machinery = match Study::new(
        study.spec.clone(),
        study.text.clone(),
        study.file.clone(),
        Arc::new(cached),
        study.base().clone(),
    ) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };

    let dir = out_dir("once");
    let (w1, c1) = timed("mc10k 1 thread", || run(&study, 1, &dir));
    let (w2, c2) = timed("mc10k 2 threads", || run(&study, 2, &dir));
    let (_, cm) = timed("mc10k machinery only, 1 thread", || {
        run(&machinery, 1, &dir)
    });
    let (_, ce) = timed("  of which the runs alone (no table, no outputs)", || {
        edl_study::load::with_threads(Some(1), || {
            machinery.execute(0..machinery.len(), None).len()
        })
        .unwrap_or(0)
    });
    let records = machinery.execute(0..machinery.len(), None);
    let nominal = machinery.run_nominal();
    let names: Vec<String> = machinery
        .parameters()
        .iter()
        .map(|p| p.path.as_str().to_string())
        .collect();
    let (_, ca) = timed(
        "  result table, statistics and sensitivity (1 thread)",
        || {
            edl_study::load::with_threads(Some(1), || {
                let table = edl_study::table::ResultTable::build(names.clone(), &nominal, &records);
                edl_study::output::analyse(&machinery.spec, &table)
                    .statistics
                    .len()
            })
            .unwrap_or(0)
        },
    );
    println!(
        "machinery as issue 6 lists it (overrides, collection, statistics): {:.2} s CPU = {:.1} % of the 1-thread run",
        ce + ca,
        100.0 * (ce + ca) / c1
    );
    let _ = std::fs::remove_dir_all(&dir);
    println!(
        "machinery: per-run overrides and collection {ce:.2} s CPU, table and outputs {:.2} s CPU",
        cm - ce
    );
    println!(
        "parallel efficiency (wall) {:.0} %, CPU overhead of 2 threads {:+.1} %, machinery share (CPU) {:.1} %",
        100.0 * w1 / (2.0 * w2),
        100.0 * (c2 / c1 - 1.0),
        100.0 * cm / c1
    );

    let mut group = c.benchmark_group("study");
    group.sample_size(10);
    for threads in [1, 2] {
        let dir = out_dir(&format!("t{threads}"));
        group.bench_function(format!("mc10k_threads_{threads}"), |b| {
            b.iter(|| black_box(run(&study, threads, &dir)))
        });
        let _ = std::fs::remove_dir_all(&dir);
    }
    let dir = out_dir("machinery");
    group.bench_function("mc10k_machinery_threads_1", |b| {
        b.iter(|| black_box(run(&machinery, 1, &dir)))
    });
    let _ = std::fs::remove_dir_all(&dir);
    group.finish();
}

fn wind_monte_carlo(c: &mut Criterion) {
    edl_atmos::Us76::warm_up();
    let study = match load_study(&wind_study_path()) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    // The same study on the paper's non-rotating sphere (the example is on WGS-84 with J2).
    let mut sphere_base = study.base().clone();
    sphere_base["earth"]["model"] = Value::from("Spherical");
    let examples = wind_study_path().parent().map(std::path::Path::to_path_buf);
    let sphere = match Study::new(
        study.spec.clone(),
        study.text.clone(),
        study.file.clone(),
        Arc::new(edl_study::sim::parsim().with_base_dir(examples.as_deref())),
        sphere_base,
    ) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let dir = out_dir("wind");
    timed("mc10k wind 2 threads", || run(&study, 2, &dir));
    timed("mc10k wind on the sphere 2 threads", || {
        run(&sphere, 2, &dir)
    });
    let mut group = c.benchmark_group("study");
    group.sample_size(10);
    group.bench_function("mc10k_wind_threads_2", |b| {
        b.iter(|| black_box(run(&study, 2, &dir)))
    });
    group.bench_function("mc10k_wind_sphere_threads_2", |b| {
        b.iter(|| black_box(run(&sphere, 2, &dir)))
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, monte_carlo, wind_monte_carlo);
criterion_main!(benches);
