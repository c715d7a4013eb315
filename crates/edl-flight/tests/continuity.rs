//! Continuity at the hand-off: the canopy phases start from the free fall's last state, bit
//! for bit, in the same frame and at the same time.

use std::path::{Path, PathBuf};

use edl_flight::{FlightCase, FlightOutput, run_in};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn stratos3() -> (FlightCase, FlightOutput) {
    let path = examples().join("stratos3_flight.ron");
    let case = FlightCase::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
    let out = run_in(&case, Some(&examples())).unwrap_or_else(|e| panic!("{e}"));
    (case, out)
}

#[test]
fn the_handed_over_state_is_bit_identical() {
    let (_, out) = stratos3();
    let end = out
        .free_fall
        .events()
        .last()
        .map(|e| e.sample)
        .unwrap_or_else(|| panic!("no free-fall events"));
    let start = &out.canopies.events()[0];
    let eci = |name: &str| end.get(name).unwrap_or(f64::NAN);
    let free_end = [
        eci("eci_x_m"),
        eci("eci_y_m"),
        eci("eci_z_m"),
        eci("eci_vx_m_s"),
        eci("eci_vy_m_s"),
        eci("eci_vz_m_s"),
    ];
    for (a, b) in free_end.iter().zip(&start.state) {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "{free_end:?} vs {:?}",
            start.state
        );
    }
    assert_eq!(end.time_s().to_bits(), start.time_s.to_bits());
    let h = out.handoff();
    assert_eq!(h.time_s.to_bits(), start.time_s.to_bits());
    // ParSim places the handed-over state where TumSim left it: the same altitude (the two
    // use different geodetic routines: 1e-6 m), and the drogue fires at that instant.
    assert!(
        (start.altitude_m - h.altitude_m).abs() < 1e-6,
        "{} vs {}",
        start.altitude_m,
        h.altitude_m
    );
    assert!((h.altitude_m - 4000.0).abs() < 1e-6, "{}", h.altitude_m);
    let drogue = &out.summary().descent.stages[0];
    assert_eq!(
        drogue.deploy.map(|d| d.time_s.to_bits()),
        Some(h.time_s.to_bits())
    );
    println!("{}", out.print_report());
}
