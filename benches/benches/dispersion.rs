//! Speed of the landing analysis (issue 16): dispersion statistics, zones and every export of
//! a 10 000-run study.
//!
//! Targets: the dispersion statistics, the zones and all exports (dispersion.json,
//! landing.geojson, landing.kml, landing_map.svg) for 10 000 runs ≤ 0.3 s; the whole
//! 10 000-run Stratos III wind Monte Carlo with them ≤ 4 s on 2 threads.
//!
//! Setup: examples/stratos3_dispersion.ron (the Stratos III wind Monte Carlo with a sounding
//! ensemble, a recovery circle and an 11-vertex keep-out polygon) with `runs: 10000`, run once
//! on 2 threads; its wall time and CPU time (user + system, /proc/self/stat, Linux) are
//! printed, as benches/study.rs does. Then, on its table of results:
//! - `landing_10k_analysis`: landing points, mean, covariance, 6 ellipses with containment,
//!   CEP, and the zone membership and probabilities ([`LandingAnalysis::compute`]);
//! - `landing_10k_outputs`: the same plus writing dispersion.json, landing.geojson, landing.kml
//!   and landing_map.svg ([`edl_study::landing_outputs::write`]) into a temporary folder.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use edl_study::landing::{LandingAnalysis, probabilities};
use edl_study::output::{Analysis, Context};
use edl_study::provenance::Provenance;
use edl_study::study_geo::StudyGeo;
use edl_study::{RunOptions, load_study, run_study};

fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit(')').next()?;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn bench(c: &mut Criterion) {
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .canonicalize()
        .expect("the examples folder");
    let text = std::fs::read_to_string(examples.join("stratos3_dispersion.ron"))
        .expect("examples/stratos3_dispersion.ron");
    let text = text.replace("runs: 2000,", "runs: 10000,").replace(
        "base: File(\"stratos3_wind.ron\")",
        &format!(
            "base: File(\"{}\")",
            examples.join("stratos3_wind.ron").display()
        ),
    );
    let tmp = std::env::temp_dir().join(format!("edl-bench-dispersion-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("a temporary folder");
    let file = tmp.join("study.ron");
    std::fs::write(&file, text).expect("the study file");
    let study = load_study(&file).expect("the study");
    let options = RunOptions {
        threads: Some(2),
        runs: None,
        ..RunOptions::default()
    };
    let (wall, cpu) = (Instant::now(), cpu_seconds());
    let outcome = run_study(&study, &tmp.join("whole"), &options, None).expect("the study runs");
    let wall = wall.elapsed().as_secs_f64();
    match (cpu, cpu_seconds()) {
        (Some(a), Some(b)) => println!(
            "whole 10 000-run dispersion study with every output, 2 threads: {wall:.2} s wall, {:.2} s CPU",
            b - a
        ),
        _ => println!(
            "whole 10 000-run dispersion study with every output, 2 threads: {wall:.2} s wall"
        ),
    }
    let table = outcome.table;
    let nominal = study.run_nominal_checked().expect("the nominal run");
    let geo = StudyGeo::prepare(&study, &nominal, true).expect("the geography");
    let probs = probabilities(&study.spec);
    let provenance = Provenance::new(study.text.as_bytes(), study.seed(), None);
    let ctx = Context {
        spec: &study.spec,
        text: &study.text,
        provenance: &provenance,
        simulator: study.simulator_name(),
        overrides: &[],
        geo: Some(&geo),
    };
    let out = tmp.join("landing");
    std::fs::create_dir_all(&out).expect("a temporary folder");

    // The machine may be shared: the process's CPU time per iteration (both threads) beside
    // the wall time, over 10 iterations of the outputs.
    let outputs = || {
        let landing = LandingAnalysis::compute(&table, &geo, &probs);
        let feasible = landing
            .as_ref()
            .map(|l| {
                (0..table.len())
                    .filter(|&i| {
                        let z = l.row_zones[i];
                        z.landed && z.in_recovery && !z.in_keep_out
                    })
                    .collect()
            })
            .unwrap_or_default();
        let a = Analysis {
            statistics: Vec::new(),
            violations: Vec::new(),
            failures: (0, table.len()),
            feasible,
            optimum: None,
            sensitivity: Vec::new(),
            warnings: (0, 0),
            notes: Vec::new(),
            landing,
        };
        edl_study::landing_outputs::write(&out, &ctx, &table, &a).expect("the outputs")
    };
    let (wall, cpu) = (Instant::now(), cpu_seconds());
    for _ in 0..10 {
        black_box(outputs());
    }
    let wall = wall.elapsed().as_secs_f64() / 10.0;
    if let (Some(a), Some(b)) = (cpu, cpu_seconds()) {
        println!(
            "landing analysis and outputs of 10 000 runs: {:.0} ms wall, {:.0} ms CPU per iteration",
            1e3 * wall,
            1e3 * (b - a) / 10.0
        );
    }

    let mut g = c.benchmark_group("dispersion");
    g.sample_size(20);
    g.bench_function("landing_10k_analysis", |b| {
        b.iter(|| black_box(LandingAnalysis::compute(black_box(&table), &geo, &probs)))
    });
    g.bench_function("landing_10k_outputs", |b| b.iter(|| black_box(outputs())));
    g.finish();
    let _ = std::fs::remove_dir_all(&tmp);
}

criterion_group!(benches, bench);
criterion_main!(benches);
