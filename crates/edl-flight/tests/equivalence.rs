//! Equivalence: a flight whose 6DOF phase is a drag-only body equal to the ParSim body
//! reproduces the pure ParSim 3-D run (issue 15: landing point within 0.1 m, every event time
//! within 1e-3 s), on the rotating WGS-84 Earth with J2 gravity in the El Arenosillo sounding
//! wind (examples/stratos3_wind.ron), both integrated tightly (rtol = atol = 1e-10) so that
//! what remains is the models', not the integrators', difference.

mod common;

use common::{drag_only_twin, examples, parsim_example};

#[test]
fn a_drag_only_free_fall_reproduces_parsim() {
    let mut p = parsim_example("stratos3_wind.ron");
    p.integration.rtol = 1e-10;
    p.integration.atol = 1e-10;
    let flight = drag_only_twin(&p, 1e-10);
    flight.validate().unwrap_or_else(|e| panic!("{e}"));
    let dir = examples();
    let pure = edl_parsim::run_in(&p, Some(&dir)).unwrap_or_else(|e| panic!("{e}"));
    let out = edl_flight::run_in(&flight, Some(&dir)).unwrap_or_else(|e| panic!("{e}"));

    let a = &pure.summary().landing;
    let b = &out.summary().descent.landing;
    let (dn, de) = (b.north_m - a.north_m, b.east_m - a.east_m);
    let miss = dn.hypot(de);
    println!(
        "landing: ParSim {:.4} N {:.4} E m, {:.6} s; flight {:.4} N {:.4} E m, {:.6} s; \
         miss {miss:.3e} m",
        a.north_m, a.east_m, a.time_s, b.north_m, b.east_m, b.time_s
    );
    assert!(miss < 0.1, "landing points {miss} m apart");
    assert!((a.speed_m_s - b.speed_m_s).abs() < 1e-3 * a.speed_m_s);

    // ParSim's events after its release; the flight's canopy events after its start.
    let pe: Vec<_> = pure.events().iter().skip(1).collect();
    let fe: Vec<_> = out.canopies.events().iter().skip(1).collect();
    assert_eq!(pe.len(), fe.len());
    let mut worst: f64 = 0.0;
    for (x, y) in pe.iter().zip(&fe) {
        assert_eq!((&x.kind, &x.stage), (&y.kind, &y.stage));
        let dt = (x.time_s - y.time_s).abs();
        worst = worst.max(dt);
        assert!(
            dt < 1e-3,
            "{} {}: {} vs {} s",
            x.kind,
            x.stage,
            x.time_s,
            y.time_s
        );
    }
    // the hand-off is the drogue's trigger, ParSim's first event after its release
    let dt = (out.handoff().time_s - pe[0].time_s).abs();
    println!(
        "{} events, worst time difference {worst:.3e} s, hand-off {dt:.3e} s",
        pe.len()
    );
    assert!(dt < 1e-3);
}
