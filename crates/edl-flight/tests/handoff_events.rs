//! The hand-off events besides an altitude: the first stage's `MachBelow` and
//! `DynamicPressureBelow` triggers, and the attitude condition `free_fall.attitude_handoff`,
//! on the Stratos III flight (examples/stratos3_flight.ron). Each is checked against the
//! trajectory the free fall wrote, not against the event machinery that found it.

mod common;

use common::{examples, flight_example};
use edl_flight::{FlightCase, FlightOutput};
use edl_parsim::Trigger;
use edl_tumsim::case::AttitudeHold;

fn run(flight: &FlightCase) -> FlightOutput {
    edl_flight::run_in(flight, Some(&examples())).unwrap_or_else(|e| panic!("{e}"))
}

/// The free fall's samples of column `name`, with their times.
fn column(out: &FlightOutput, name: &str) -> Vec<(f64, f64)> {
    out.free_fall
        .samples()
        .iter()
        .map(|s| (s.time_s(), s.get(name).unwrap()))
        .collect()
}

/// The hand-off state continues the free fall bit for bit, whatever ended it.
fn assert_continuous(out: &FlightOutput) {
    let h = out.handoff();
    let start = &out.canopies.events()[0].state;
    assert_eq!(start[..3], h.position_eci_m);
    assert_eq!(start[3..], h.velocity_eci_m_s);
}

#[test]
fn mach_trigger_hands_off_after_the_peak() {
    let mut flight = flight_example("stratos3_flight.ron");
    flight.stages[0].trigger = Trigger::MachBelow { mach: 1.2 };
    let out = run(&flight);
    let h = out.handoff();
    assert_eq!(h.reason, "trigger_mach");
    // Located to 1e-10 s: the Mach number there is the trigger's to far better than 1e-6.
    assert!((h.mach - 1.2).abs() < 1e-6, "{}", h.mach);
    // The free fall went supersonic first ("after the peak"): a sample above 1.2 before the
    // hand-off, and none of the samples after the peak below 1.2.
    let mach = column(&out, "mach");
    let (t_peak, peak) = mach
        .iter()
        .copied()
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!(peak > 1.2 && t_peak < h.time_s, "peak {peak} at {t_peak} s");
    assert!(
        mach.iter()
            .filter(|(t, _)| *t > t_peak && *t < h.time_s)
            .all(|(_, m)| *m > 1.2 - 1e-9)
    );
    assert_continuous(&out);
    assert!(out.summary().descent.landing.speed_m_s > 10.0);
    println!(
        "Mach 1.2 hand-off at {:.3} s, {:.1} m (peak Mach {peak:.3} at {t_peak:.1} s)",
        h.time_s, h.altitude_m
    );
}

#[test]
fn dynamic_pressure_trigger_and_first_of_with_an_altitude() {
    let mut flight = flight_example("stratos3_flight.ron");
    let q_limit = 10_000.0;
    flight.stages[0].trigger = Trigger::DynamicPressureBelow {
        dynamic_pressure_pa: q_limit,
    };
    let out = run(&flight);
    let h = out.handoff();
    assert_eq!(h.reason, "trigger_dynamic_pressure");
    assert!(
        (h.dynamic_pressure_pa / q_limit - 1.0).abs() < 1e-9,
        "{}",
        h.dynamic_pressure_pa
    );
    let q = column(&out, "dynamic_pressure_Pa");
    assert!(q.iter().any(|(t, v)| *v > q_limit && *t < h.time_s));
    assert_continuous(&out);
    // FirstOf the same q and an altitude above that hand-off: the altitude comes first.
    let above = h.altitude_m + 500.0;
    flight.stages[0].trigger = Trigger::FirstOf {
        triggers: vec![
            Trigger::DynamicPressureBelow {
                dynamic_pressure_pa: q_limit,
            },
            Trigger::AltitudeBelow { altitude_m: above },
        ],
    };
    let first = run(&flight);
    assert_eq!(first.handoff().reason, "trigger_altitude");
    assert!((first.handoff().altitude_m - above).abs() < 1e-6);
    assert!(first.handoff().time_s < h.time_s);
}

/// A release tumbling at 30°/s in pitch: the base (the bay) sweeps through the wake once a
/// turn, too briefly to count, until the aerodynamics settle the nose cone nose first. The
/// attitude hand-off (bay within 10° of the wake for 3 s) must come exactly 3 s after the last
/// time the bay was more than 10° off, as the free fall's trajectory shows it (sampled every
/// 2 ms), and before the back-up trigger at 4000 m.
#[test]
fn attitude_condition_held_for_its_time() {
    let mut flight = flight_example("stratos3_flight.ron");
    flight.free_fall.initial.q_deg_s = 30.0;
    flight.free_fall.output_step_s = 0.002;
    // The trajectory's size budget (1e6 samples up to the end time) allows 2 ms up to 600 s.
    flight.integration.max_time_s = 600.0;
    let hold = AttitudeHold {
        max_bay_flow_angle_deg: 10.0,
        hold_s: 3.0,
        armed_below_altitude_m: None,
    };
    flight.free_fall.attitude_handoff = Some(hold);
    let out = run(&flight);
    let h = out.handoff();
    assert_eq!(h.reason, "attitude");
    assert!(h.altitude_m > 4000.0);
    assert!(h.bay_flow_angle_deg <= 10.0);
    let bay = column(&out, "bay_flow_angle_deg");
    let (t_last_off, _) = *bay
        .iter()
        .rev()
        .find(|(t, a)| *t < h.time_s && *a > 10.0)
        .expect("the tumbling bay was off the wake at some time");
    // The condition began between that sample and the next one (2 ms later).
    let began = h.time_s - hold.hold_s;
    assert!(
        began >= t_last_off && began <= t_last_off + 0.002 + 1e-9,
        "hold began at {began} s, last sample off the wake at {t_last_off} s"
    );
    // It had swept through the wake before: the tumble's brief passes did not count.
    assert!(
        bay.iter().any(|(t, a)| *t < t_last_off && *a <= 10.0),
        "no brief pass through the wake before the hold"
    );
    assert_continuous(&out);
    println!(
        "attitude hand-off at {:.3} s, {:.1} m, bay {:.3} deg (last off the wake at {t_last_off:.3} s)",
        h.time_s, h.altitude_m, h.bay_flow_angle_deg
    );

    // Armed only below 10 km: the hold starts at the arming altitude if the bay is already in
    // the wake there, and the hand-off comes 3 s later.
    flight.free_fall.attitude_handoff = Some(AttitudeHold {
        armed_below_altitude_m: Some(10_000.0),
        ..hold
    });
    let armed = run(&flight);
    let a = armed.handoff();
    assert_eq!(a.reason, "attitude");
    let altitude = column(&armed, "altitude_m");
    let (t_arm, _) = *altitude
        .iter()
        .find(|(_, z)| *z <= 10_000.0)
        .expect("fell through 10 km");
    assert!(
        h.altitude_m > 10_000.0,
        "the unarmed hold should end above 10 km for this check"
    );
    assert!(
        (a.time_s - hold.hold_s - t_arm).abs() <= 0.002 + 1e-9,
        "armed hold began at {} s, the fall crossed 10 km at {t_arm} s",
        a.time_s - hold.hold_s
    );
}

#[test]
fn attitude_handoff_errors_name_the_flight_field() {
    let mut flight = flight_example("stratos3_flight.ron");
    flight.free_fall.attitude_handoff = Some(AttitudeHold {
        max_bay_flow_angle_deg: 200.0,
        hold_s: 1.0,
        armed_below_altitude_m: None,
    });
    let e = flight.validate().unwrap_err().to_string();
    assert!(
        e.contains("free_fall.attitude_handoff.max_bay_flow_angle_deg") && e.contains("200"),
        "{e}"
    );
    flight.free_fall.attitude_handoff = Some(AttitudeHold {
        max_bay_flow_angle_deg: 20.0,
        hold_s: -1.0,
        armed_below_altitude_m: None,
    });
    let e = flight.validate().unwrap_err().to_string();
    assert!(e.contains("free_fall.attitude_handoff.hold_s"), "{e}");
    flight.free_fall.attitude_handoff = None;
    flight.stages[0].trigger = Trigger::MachBelow { mach: 0.0 };
    let e = flight.validate().unwrap_err().to_string();
    assert!(e.contains("stages[0].trigger"), "{e}");
}
