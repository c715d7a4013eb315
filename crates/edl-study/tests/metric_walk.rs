//! A study's runs reduced from their typed summaries ([`Simulator::run_metrics`], the walk of
//! `edl_study::metric_walk`) give the metrics and the warning count of their JSON values
//! ([`Simulator::run`] then `metrics::visit`): every name, every value bit for bit, every check
//! flag, on each simulator's examples (stages with and without deployments, reefing peaks,
//! elastic lines, mass variants, wind, TumSim's free fall, the flight's hand-over).

use std::path::PathBuf;

use edl_study::load::load_case_value;

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

type Metrics = Vec<(String, u64, bool)>;

#[test]
fn walked_metrics_equal_those_of_the_summary_value() {
    for name in [
        "stratos3_alpha0.ron",
        "stratos3_wind.ron",
        "stratos3_reefed_main.ron",
        "stratos3_elastic.ron",
        "supermax_elastic.ron",
        "aspire_sr01.ron",
        "stratos3_tumsim.ron",
        "drama_sphere.ron",
        "stratos3_flight.ron",
        "payload_westerly.ron",
    ] {
        let (sim, case) = match load_case_value(&example(name)) {
            Ok(v) => v,
            Err(e) => panic!("{name}: {e}"),
        };
        compare(name, sim.as_ref(), &case);
    }
    // with a warning: the drogue's trigger above the release altitude
    let (sim, mut case) = load_case_value(&example("stratos3_alpha0.ron")).unwrap();
    case["stages"][0]["trigger"]["AltitudeBelow"]["altitude_m"] = serde_json::json!(1e6);
    assert_eq!(compare("stratos3_alpha0 warned", sim.as_ref(), &case), 1);
}

/// The metrics of `case` both ways, compared; returns the warning count.
fn compare(name: &str, sim: &dyn edl_study::sim::Simulator, case: &serde_json::Value) -> usize {
    {
        let summary = match sim.run(case) {
            Ok(s) => s,
            Err(e) => panic!("{name}: {e:?}"),
        };
        let mut from_value = Metrics::new();
        edl_study::metrics::visit(&summary, &mut |n, v, c| {
            from_value.push((n.to_string(), v.to_bits(), c));
        });
        let mut walked = Metrics::new();
        let warnings = match sim.run_metrics(case, &mut |n, v, c| {
            walked.push((n.to_string(), v.to_bits(), c));
        }) {
            Ok(w) => w,
            Err(e) => panic!("{name}: {e:?}"),
        };
        assert_eq!(
            warnings,
            edl_study::sim::warning_count(&summary),
            "{name}: warnings"
        );
        assert!(
            from_value.len() > 20,
            "{name}: {} metrics",
            from_value.len()
        );
        from_value.sort();
        walked.sort();
        assert_eq!(walked, from_value, "{name}");
        println!("{name}: {} metrics, {warnings} warnings", walked.len());
        warnings
    }
}
