//! Speed of the plots and the HTML report (issue 18).
//!
//! Targets: every plot and report.html of the 10 000-run Monte Carlo
//! (examples/stratos3_montecarlo.ron) ≤ 0.5 s; of a single run (examples/stratos3_wind.ron)
//! ≤ 50 ms.
//!
//! Setup: the study is run once on 2 threads into a temporary folder, its analysis computed
//! once ([`edl_study::output::analyse_with`]); the ParSim case is run once. Then:
//! - `study_10k_plots_and_report`: the study's plots ([`edl_study::plots::write_plots`]), the
//!   landing outputs with landing_map.svg ([`edl_study::landing_outputs::write`]) and
//!   report.html ([`edl_study::report_html::study_report`]) written into a temporary folder;
//! - `single_run_plots_and_report`: the run's plots ([`edl_study::run_plots::parsim_plots`]),
//!   stamped and written, and its report.html ([`edl_study::report_html::run_report`]).
//!
//! The machine may be shared: the process's CPU time per iteration is printed beside the wall
//! time, as benches/dispersion.rs does.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use edl_study::output::{Context, analyse_with, key_metrics, write_atomic};
use edl_study::plot::Marker;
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

/// Runs `f` 10 times and prints its wall and CPU time per iteration.
fn timed(what: &str, f: &dyn Fn()) {
    let (wall, cpu) = (Instant::now(), cpu_seconds());
    for _ in 0..10 {
        f();
    }
    let wall = wall.elapsed().as_secs_f64() / 10.0;
    match (cpu, cpu_seconds()) {
        (Some(a), Some(b)) => println!(
            "{what}: {:.1} ms wall, {:.1} ms CPU per iteration",
            1e3 * wall,
            1e3 * (b - a) / 10.0
        ),
        _ => println!("{what}: {:.1} ms wall per iteration", 1e3 * wall),
    }
}

fn single_run(examples: &Path, out: &Path) -> impl Fn() + use<> {
    let file = examples.join("stratos3_wind.ron");
    let text = std::fs::read_to_string(&file).expect("examples/stratos3_wind.ron");
    let case = edl_parsim::ParSimCase::from_ron_str_in(&text, "stratos3_wind.ron", Some(examples))
        .expect("the case");
    let run = edl_parsim::run_in(&case, Some(examples)).expect("the run");
    let summary = edl_study::serde_json::to_value(run.summary()).expect("the summary");
    let provenance = Provenance::new(text.as_bytes(), 0, None);
    let out = out.to_path_buf();
    std::fs::create_dir_all(&out).expect("a temporary folder");
    move || {
        let series = |c: &str| run.series(c);
        let columns: Vec<String> = run
            .trajectory_columns()
            .into_iter()
            .filter(|c| c.ends_with("_N"))
            .collect();
        let columns: Vec<&str> = columns.iter().map(String::as_str).collect();
        let events: Vec<Marker> = run
            .events()
            .iter()
            .map(|e| {
                (
                    edl_study::run_plots::event_label(&e.kind, &e.stage),
                    e.time_s,
                )
            })
            .collect();
        let line = provenance.line();
        for (name, svg) in
            edl_study::run_plots::parsim_plots(&case.name, &series, &columns, &events, &summary)
        {
            let svg = edl_study::plot::stamp(svg.expect("a plot"), &line);
            write_atomic(&out.join(name), svg.as_bytes()).expect("written");
        }
        let html = edl_study::report_html::run_report(
            &out,
            &case.name,
            "ParSim",
            &summary,
            &events,
            &provenance,
        );
        edl_study::report_html::write(&out, &html).expect("written");
    }
}

fn bench(c: &mut Criterion) {
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .canonicalize()
        .expect("the examples folder");
    let tmp = std::env::temp_dir().join(format!("edl-bench-reports-{}", std::process::id()));
    let single_dir = tmp.join("single");
    let single = single_run(&examples, &single_dir);
    timed("plots and report.html of a single ParSim run", &single);

    let study = load_study(&examples.join("stratos3_montecarlo.ron")).expect("the study");
    let options = RunOptions {
        threads: Some(2),
        ..RunOptions::default()
    };
    let outcome = run_study(&study, &tmp.join("whole"), &options, None).expect("the study runs");
    let table = outcome.table;
    let nominal = study.run_nominal_checked().expect("the nominal run");
    let geo = StudyGeo::prepare(&study, &nominal, true).expect("the geography");
    let provenance = Provenance::new(study.text.as_bytes(), study.seed(), None);
    let ctx = Context {
        spec: &study.spec,
        text: &study.text,
        provenance: &provenance,
        simulator: study.simulator_name(),
        overrides: &[],
        geo: Some(&geo),
    };
    let analysis = analyse_with(&study.spec, &table, Some(&geo));
    let key = key_metrics(&study.spec, &table);
    let out = tmp.join("study");
    std::fs::create_dir_all(&out).expect("a temporary folder");
    let outputs = || {
        let written =
            edl_study::plots::write_plots(&out, &ctx, &table, &key, &analysis).expect("the plots");
        black_box(written);
        let landing =
            edl_study::landing_outputs::write(&out, &ctx, &table, &analysis).expect("landing");
        black_box(landing);
        let html = edl_study::report_html::study_report(
            &out,
            &study.spec,
            study.simulator_name(),
            &table,
            &analysis,
            &provenance,
        );
        edl_study::report_html::write(&out, &html).expect("written");
    };
    timed(
        "plots and report.html of the 10 000-run Monte Carlo",
        &outputs,
    );

    let mut g = c.benchmark_group("reports");
    g.sample_size(10);
    g.bench_function("study_10k_plots_and_report", |b| b.iter(&outputs));
    g.bench_function("single_run_plots_and_report", |b| b.iter(&single));
    g.finish();
    let _ = std::fs::remove_dir_all(&tmp);
}

criterion_group!(benches, bench);
criterion_main!(benches);
