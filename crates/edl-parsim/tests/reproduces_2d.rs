//! The paper's 2-D cases are a special case of the 3-D model: on the non-rotating sphere
//! without wind, heading east from latitude 0, longitude 0, the 3-D ParSim reproduces the
//! figures of the 2-D implementation it replaced.
//!
//! Reference: edl 2-D implementation, commit 7afe5d9, rtol = atol = 1e-12 (a one-point grid
//! study overriding `integration.rtol` and `integration.atol`). Bars (issue 13): every figure
//! within 1e-9 relative, every event time within 1e-6 s. (Measured when this test was written:
//! 1e-10 relative and 4e-10 s on these figures.)

mod common;

use common::example;
use edl_parsim::{ParSimCase, Summary};

const REL: f64 = 1e-9;
const EVENT_TIME_S: f64 = 1e-6;

fn tight(name: &str) -> Summary {
    let mut case: ParSimCase = example(name);
    case.integration.rtol = 1e-12;
    case.integration.atol = 1e-12;
    match edl_parsim::run_summary_in(&case, None) {
        Ok(s) => s,
        Err(e) => panic!("{name}: {e}"),
    }
}

fn close(what: &str, value: f64, reference: f64) {
    let rel = (value - reference).abs() / reference.abs();
    assert!(
        rel <= REL,
        "{what}: {value} vs 2-D {reference} (relative {rel:e})"
    );
}

fn same_time(what: &str, value: f64, reference: f64) {
    let d = (value - reference).abs();
    assert!(
        d <= EVENT_TIME_S,
        "{what}: {value} s vs 2-D {reference} s ({d:e} s)"
    );
}

#[test]
fn stratos3_alpha0_reproduces_the_2d_figures() {
    let s = tight("stratos3_alpha0.ron");
    let deploy = |k: usize| match s.stages[k].deploy {
        Some(d) => d.time_s,
        None => panic!("stage {k} not deployed"),
    };
    same_time("drogue deployment", deploy(0), 203.130_524_042_058_03);
    same_time("main deployment", deploy(1), 247.697_676_917_731_1);
    same_time("landing", s.landing.time_s, 317.687_947_664_775_4);
    close("landing speed", s.landing.speed_m_s, 13.624_855_722_036_829);
    close("maximum Mach", s.max_mach, 3.579_820_065_034_424_3);
    // the 2-D case lies in the equatorial plane: no drift across it
    assert!(s.landing.north_m.abs() < 1e-6, "{}", s.landing.north_m);
    close("drift = range", s.landing.drift_m, s.landing.range_m);
}

#[test]
fn aspire_reproduces_the_2d_deployment() {
    let s = tight("aspire_sr01.ron");
    let Some(d) = s.stages[0].deploy else {
        panic!("not deployed")
    };
    close("deployment altitude", d.altitude_m, 42_377.517_923_168_84);
    close("deployment Mach", d.mach, 1.767_057_418_361_909);
}
