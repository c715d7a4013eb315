//! Barometric trigger sensors in a run (issue 14, "Trigger sensors"; model in
//! `edl_parsim::sensor`), on the Stratos III α = 0 case (drogue at 4000 m, main at 1000 m):
//!
//! 1. An ideal sensor (no noise, no lag) reproduces the exact trigger: `BarometricBelow` at
//!    1 kHz fires in [t_exact, t_exact + 1 ms] of the `AltitudeBelow` event, and the filtered
//!    reading at firing is the true altitude there.
//! 2. A lag τ on a steady descent delays the trigger by τ within 1 % (closed form: the discrete
//!    filter's delay d = Δt·e^(−Δt/τ)/(1 − e^(−Δt/τ)), plus at most one sample).
//! 3. Apogee detection on a climbing release: `AfterApogee(delay_s)` fires delay_s after the
//!    first sample past the apex (the apex located on a 1 ms trajectory as the sign change of
//!    the vertical speed), within one sample interval.
//! 4. Noise: reproducible from the seed (same seed, same summary, bit for bit), a different
//!    seed a different trigger, and the reading at firing within 5σ of the true altitude.
//! 5. Bad sensors are rejected with the field path and the allowed range.

mod common;

use edl_parsim::{BaroSensor, ParSimCase, Trigger, run};

fn stratos3() -> ParSimCase {
    common::example("stratos3_alpha0.ron")
}

fn sensor(noise_m: f64, lag_s: f64, sample_rate_hz: f64, seed: u64) -> BaroSensor {
    BaroSensor {
        noise_m,
        lag_s,
        sample_rate_hz,
        seed,
    }
}

fn deploy_time(case: &ParSimCase, stage: usize) -> f64 {
    let out = run(case).unwrap_or_else(|e| panic!("{e}"));
    out.summary().stages[stage]
        .deploy
        .as_ref()
        .map_or(f64::NAN, |d| d.time_s)
}

#[test]
fn an_ideal_sensor_reproduces_the_exact_trigger() {
    let exact = stratos3();
    let t_exact = deploy_time(&exact, 1);
    let mut case = exact.clone();
    case.stages[1].trigger = Trigger::BarometricBelow {
        altitude_m: 1000.0,
        sensor: sensor(0.0, 0.0, 1000.0, 0),
    };
    case.validate().unwrap_or_else(|e| panic!("{e}"));
    let out = run(&case).unwrap_or_else(|e| panic!("{e}"));
    let main = &out.summary().stages[1];
    let deploy = main.deploy.as_ref().map_or(f64::NAN, |d| d.time_s);
    let late = deploy - t_exact;
    assert!((0.0..=1e-3 + 1e-9).contains(&late), "{deploy} vs {t_exact}");
    // the reading at the firing sample is the true altitude there (to the event tolerance of
    // 1e-10 s times the descent speed)
    let (reading, altitude) = (
        main.trigger_sensor_altitude_m.unwrap_or(f64::NAN),
        main.deploy.as_ref().map_or(f64::NAN, |d| d.altitude_m),
    );
    assert!(reading <= 1000.0, "{reading}");
    assert!((reading - altitude).abs() < 1e-6, "{reading} vs {altitude}");
    // the drogue, untouched, deploys where it did
    assert_eq!(deploy_time(&case, 0), deploy_time(&exact, 0));
}

#[test]
fn a_lag_delays_the_trigger_by_its_time_constant() {
    let ideal = {
        let mut c = stratos3();
        c.stages[1].trigger = Trigger::BarometricBelow {
            altitude_m: 1000.0,
            sensor: sensor(0.0, 0.0, 1000.0, 0),
        };
        c
    };
    let t_ideal = deploy_time(&ideal, 1);
    for tau in [0.2, 0.5, 1.0] {
        let mut c = ideal.clone();
        c.stages[1].trigger = Trigger::BarometricBelow {
            altitude_m: 1000.0,
            sensor: sensor(0.0, tau, 1000.0, 0),
        };
        let delay = deploy_time(&c, 1) - t_ideal;
        eprintln!("lag {tau} s: trigger delayed by {delay:.6} s");
        let dt: f64 = 1e-3;
        let d = dt * (-dt / tau).exp() / (1.0 - (-dt / tau).exp());
        assert!(
            (delay - tau).abs() < 0.01 * tau,
            "τ = {tau}: delay {delay}, closed form {d} (+ one sample)"
        );
        // and the closed form itself, to a sample and the curvature of the descent
        assert!((delay - d).abs() < 2.0 * dt, "τ = {tau}: {delay} vs {d}");
    }
}

#[test]
fn apogee_detection_fires_after_the_apex() {
    let mut case = stratos3();
    // released climbing at 15 km: 600 m/s at 40° (apex near 29 km after about 40 s)
    case.initial.altitude_m = 15_000.0;
    case.initial.speed_m_s = 600.0;
    case.initial.flight_path_angle_deg = 40.0;
    case.integration.max_time_s = 1500.0;
    case.integration.output_step_s = 1e-3;
    case.stages[0].trigger = Trigger::AfterApogee {
        delay_s: 2.0,
        sensor: sensor(0.0, 0.0, 100.0, 0),
    };
    case.validate().unwrap_or_else(|e| panic!("{e}"));
    let out = run(&case).unwrap_or_else(|e| panic!("{e}"));
    let t = out.series("time_s").unwrap_or_default();
    let vz = out.series("vertical_speed_m_s").unwrap_or_default();
    let k = vz
        .windows(2)
        .position(|w| w[0] > 0.0 && w[1] <= 0.0)
        .unwrap_or_else(|| panic!("no apex"));
    let apex = t[k] + (t[k + 1] - t[k]) * vz[k] / (vz[k] - vz[k + 1]);
    let deploy = out.summary().stages[0]
        .deploy
        .as_ref()
        .map_or(f64::NAN, |d| d.time_s);
    let after = deploy - 2.0 - apex;
    assert!(
        (0.0..=0.01 + 1e-6).contains(&after),
        "deploy {deploy}, apex {apex}"
    );
}

#[test]
fn noise_is_reproducible_and_bounded() {
    let with_seed = |seed| {
        let mut c = stratos3();
        c.stages[1].trigger = Trigger::BarometricBelow {
            altitude_m: 1000.0,
            sensor: sensor(5.0, 0.1, 100.0, seed),
        };
        let out = run(&c).unwrap_or_else(|e| panic!("{e}"));
        out.summary().clone()
    };
    let (a, b, c) = (with_seed(1), with_seed(1), with_seed(2));
    assert_eq!(
        serde_json::to_string(&a).unwrap_or_default(),
        serde_json::to_string(&b).unwrap_or_default()
    );
    let time = |s: &edl_parsim::Summary| s.stages[1].deploy.as_ref().map_or(f64::NAN, |d| d.time_s);
    assert_ne!(time(&a), time(&c));
    for s in [&a, &c] {
        let main = &s.stages[1];
        let reading = main.trigger_sensor_altitude_m.unwrap_or(f64::NAN);
        let altitude = main.deploy.as_ref().map_or(f64::NAN, |d| d.altitude_m);
        assert!(reading <= 1000.0, "{reading}");
        // the filtered noise has a standard deviation below σ = 5 m (the filter averages), the
        // lag of 0.1 s at ≈ 10 m/s adds about 1 m: within 5σ + 1 m
        assert!((reading - altitude).abs() < 26.0, "{reading} vs {altitude}");
    }
}

#[test]
fn bad_sensors_are_rejected_with_their_field() {
    let cases = [
        (
            sensor(-1.0, 0.0, 100.0, 0),
            "stages[1].trigger.sensor.noise_m",
        ),
        (
            sensor(0.0, -0.5, 100.0, 0),
            "stages[1].trigger.sensor.lag_s",
        ),
        (
            sensor(0.0, 0.0, 0.0, 0),
            "stages[1].trigger.sensor.sample_rate_hz",
        ),
        (
            sensor(0.0, 0.0, f64::NAN, 0),
            "stages[1].trigger.sensor.sample_rate_hz",
        ),
        (
            sensor(0.0, 0.0, 9000.0, 0),
            "stages[1].trigger.sensor.sample_rate_hz",
        ),
    ];
    for (s, field) in cases {
        let mut c = stratos3();
        c.integration.max_time_s = 20_000.0;
        c.stages[1].trigger = Trigger::BarometricBelow {
            altitude_m: 1000.0,
            sensor: s.clone(),
        };
        let message = match c.validate() {
            Ok(()) => panic!("{s:?} accepted"),
            Err(e) => e.to_string(),
        };
        assert!(message.contains(field), "{message}");
    }
    // the last one: 9 kHz over 20 000 s is 1.8e8 samples, over the budget of 1e8
    let mut c = stratos3();
    c.integration.max_time_s = 20_000.0;
    c.stages[1].trigger = Trigger::AfterApogee {
        delay_s: 20_000.0,
        sensor: BaroSensor::default(),
    };
    let message = c
        .validate()
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(message.contains("stages[1].trigger.delay_s"), "{message}");
}
