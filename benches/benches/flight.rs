//! edl-flight benchmarks (issue 15): one Stratos III flight (examples/stratos3_flight.ron:
//! TumSim's 6DOF free fall from apogee to the drogue at 4000 m, then ParSim to the ground, in
//! the El Arenosillo sounding wind; target ≤ 8 ms), and its 1000-run Monte Carlo
//! (examples/stratos3_flight_montecarlo.ron, dispersions in both phases) on 2 threads (target
//! ≤ 5 s). Parsing is done once outside the loop; a flight run includes validation, both
//! phases, the hand-off and the summary; the study runs keep summaries only (as `edl study`).
use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use edl_flight::FlightCase;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples")
}

fn flight(c: &mut Criterion) {
    let dir = examples();
    match FlightCase::from_path(&dir.join("stratos3_flight.ron")) {
        Ok(case) => {
            let soundings = edl_atmos::SoundingCache::new();
            c.bench_function("flight_stratos3_apogee_to_ground", |b| {
                b.iter(|| {
                    edl_flight::run_shared(black_box(&case), Some(&dir), &soundings)
                        .map(|o| o.summary().descent.landing.time_s)
                })
            });
        }
        Err(e) => eprintln!("skipping the Stratos III flight: {e}"),
    }
    match edl_study::load_study(&dir.join("stratos3_flight_montecarlo.ron")) {
        Ok(study) => {
            let mut group = c.benchmark_group("flight_montecarlo");
            group.sample_size(10);
            group.measurement_time(std::time::Duration::from_secs(30));
            group.bench_function("stratos3_1000_runs_2_threads", |b| {
                b.iter(|| edl_study::load::with_threads(Some(2), || study.execute(0..1000, None)))
            });
            group.finish();
        }
        Err(e) => eprintln!("skipping the flight Monte Carlo: {e}"),
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(4));
    targets = flight
}
criterion_main!(benches);
