//! The 3-D model: the initial state and the planes it must stay in, the Coriolis deflection of
//! a drop on the rotating Earth, and the wind terms in the outputs.

mod common;

use common::example;
use edl_parsim::{EarthModel, ParSimCase};

/// Runs a case with files relative to examples/ (the wind example's sounding).
fn run(case: &ParSimCase) -> edl_parsim::RunOutput {
    match edl_parsim::run_in(case, Some(&common::root().join("examples"))) {
        Ok(o) => o,
        Err(e) => panic!("{e}"),
    }
}

fn column(out: &edl_parsim::RunOutput, name: &str) -> Vec<f64> {
    match out.series(name) {
        Some(c) => c,
        None => panic!("no column {name}"),
    }
}

/// The release state by hand: Stratos III's 100 km release, heading east from (0°, 0°) on the
/// non-rotating sphere, is x = R + h along the x axis, v = V (sin γ, cos γ, 0)·...; the first
/// event row holds it.
#[test]
fn release_state_by_hand() {
    let mut case = example("stratos3_alpha0.ron");
    case.initial.flight_path_angle_deg = 30.0;
    case.initial.speed_m_s = 200.0;
    let out = run(&case);
    let e = &out.events()[0];
    assert_eq!(e.kind, "release");
    let r = 6_371_000.0 + case.initial.altitude_m;
    let c = 30f64.to_radians().cos();
    let expected = [r, 0.0, 0.0, 100.0, 200.0 * c, 0.0];
    for (k, (a, b)) in e.state.iter().zip(expected).enumerate() {
        assert!(
            (a - b).abs() < 1e-9 * r.max(1.0),
            "component {k}: {a} vs {b}"
        );
    }
    // heading north from latitude 45°: r = (R+h)(cos 45°, 0, sin 45°), v level towards the pole
    case.initial.latitude_deg = 45.0;
    case.initial.heading_deg = 0.0;
    case.initial.flight_path_angle_deg = 0.0;
    let out = run(&case);
    let s = out.events()[0].state;
    let h = 0.5f64.sqrt();
    let expected = [r * h, 0.0, r * h, -200.0 * h, 0.0, 200.0 * h];
    for (k, (a, b)) in s.iter().zip(expected).enumerate() {
        assert!((a - b).abs() < 1e-6, "component {k}: {a} vs {b}");
    }
}

/// Heading north from the equator on the non-rotating sphere, no wind: the trajectory stays in
/// the meridian plane of longitude 0 (y = 0) to 1e-9 m, and lands due north.
#[test]
fn a_northward_run_stays_in_its_meridian_plane() {
    let mut case = example("stratos3_alpha0.ron");
    case.initial.heading_deg = 0.0;
    case.initial.speed_m_s = 300.0;
    let out = run(&case);
    for e in out.events() {
        assert!(e.state[1].abs() < 1e-9, "{}: y = {}", e.kind, e.state[1]);
    }
    let east = column(&out, "east_m");
    assert!(east.iter().all(|e| e.abs() < 1e-9));
    let l = &out.summary().landing;
    assert!(
        l.north_m > 1000.0 && (l.bearing_deg.abs() < 1e-9 || (l.bearing_deg - 360.0).abs() < 1e-9)
    );
    assert!(
        (l.north_m - l.range_m).abs() < 1e-6,
        "{} vs {}",
        l.north_m,
        l.range_m
    );
}

/// Coriolis: a body dropped from rest (relative to the rotating sphere) at latitude φ in
/// vacuum-like conditions (no drag) lands east of the point below it by
/// x_east ≈ (1/3) ω g t³ cos φ (first order in ω). Dropped from 1000 m at 30°: t ≈ 14.3 s,
/// x ≈ 0.19 m. Second-order terms (ω² h, the curvature, the change of g with height) are
/// below 1e-3 relative here; the bar is 1 %. The southward drift of the centrifugal term on a
/// sphere is checked alike.
#[test]
fn a_drop_on_the_rotating_earth_lands_east_by_the_coriolis_deflection() {
    let mut case = example("stratos3_alpha0.ron");
    case.earth.model = EarthModel::RotatingSphere;
    case.initial.latitude_deg = 30.0;
    case.initial.altitude_m = 1000.0;
    case.initial.speed_m_s = 0.0;
    case.initial.flight_path_angle_deg = 0.0;
    case.body.drag = edl_parsim::BodyDrag::Constant { cd: 0.0 };
    case.stages.clear();
    case.ballistic = true;
    case.integration.rtol = 1e-12;
    case.integration.atol = 1e-12;
    let out = run(&case);
    let l = &out.summary().landing;
    let omega = case.earth.rotation_rad_s;
    let r = case.earth.radius_m;
    let g = case.earth.mu_m3_s2 / (r * r);
    let t = l.time_s;
    let expected = omega * g * t.powi(3) * 30f64.to_radians().cos() / 3.0;
    assert!(
        (l.east_m - expected).abs() < 0.01 * expected,
        "east {} m vs (1/3) ω g t³ cos φ = {expected} m",
        l.east_m
    );
    // and the free-fall time √(2h/g_eff), g_eff = g − ω² R cos² φ (the centrifugal part);
    // the change of g over the 1000 m (3e-4 relative) moves it by 2e-3 s
    let g_eff = g - omega * omega * r * 30f64.to_radians().cos().powi(2);
    assert!((t - (2.0 * 1000.0 / g_eff).sqrt()).abs() < 5e-3, "{t}");
    // On a rotating *sphere* (not the equilibrium ellipsoid) the centrifugal acceleration has a
    // horizontal part ω² R sin φ cos φ towards the equator: ½ ω² R sin φ cos φ t² south.
    let (s, c) = 30f64.to_radians().sin_cos();
    let south = 0.5 * omega * omega * r * s * c * t * t;
    assert!(
        (l.north_m + south).abs() < 0.01 * south,
        "north {} vs {}",
        l.north_m,
        -south
    );
}

/// The wind terms: in a constant wind in a uniform atmosphere under one open canopy, every
/// row's airspeed is |v_ground − w| (north, east and vertical components) to 1e-9, and the
/// wind columns are the wind.
#[test]
fn the_airspeed_is_the_ground_velocity_less_the_wind() {
    let text = r#"ParSimCase(
        earth: (model: Spherical),
        atmosphere: Constant(density_kg_m3: 1.0, speed_of_sound_m_s: 340.0),
        wind: Constant(north_m_s: 3.0, east_m_s: -7.0),
        initial: (altitude_m: 3000.0, speed_m_s: 20.0, flight_path_angle_deg: -30.0, heading_deg: 45.0),
        body: (mass_kg: 10.0, diameter_m: 0.2, nose_radius_m: 0.1, drag: Constant(cd: 0.5)),
        stages: [(name: "main", area_m2: 10.0, cd0: 0.8, trigger: TimeAfterRelease(time_s: 0.0), inflation: Instant)],
    )"#;
    let case = match ParSimCase::from_ron_str(text, "wind.ron") {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    let out = run(&case);
    let gs = column(&out, "ground_speed_m_s");
    let hd = column(&out, "heading_deg");
    let vv = column(&out, "vertical_speed_m_s");
    let va = column(&out, "airspeed_m_s");
    let wn = column(&out, "wind_north_m_s");
    let we = column(&out, "wind_east_m_s");
    assert!(va.len() > 100);
    for i in 0..va.len() {
        assert_eq!((wn[i], we[i]), (3.0, -7.0));
        let (n, e) = (
            gs[i] * hd[i].to_radians().cos(),
            gs[i] * hd[i].to_radians().sin(),
        );
        let expected = ((n - 3.0).powi(2) + (e + 7.0).powi(2) + vv[i].powi(2)).sqrt();
        assert!(
            (va[i] - expected).abs() < 1e-9 * expected.max(1.0),
            "row {i}: {} vs {expected}",
            va[i]
        );
    }
    // drift: once steady, the ground track moves with the wind, towards the north-west
    let l = &out.summary().landing;
    assert!(
        l.north_m > 0.0 && l.east_m < 0.0,
        "{} {}",
        l.north_m,
        l.east_m
    );
    assert!(l.bearing_deg > 270.0 && l.bearing_deg < 360.0);
}

/// `range_m` with `launch_site` is rejected, naming the field; a heading of 360° too.
#[test]
fn range_with_a_launch_site_is_rejected() {
    let base = std::fs::read_to_string(common::root().join("examples/stratos3_alpha0.ron"))
        .unwrap_or_default();
    let text = base
        .replacen("range_m: 0.0,", "range_m: 5.0, heading_deg: 90.0,", 1)
        .replacen(
            "atmosphere: Us76,",
            "atmosphere: Us76, launch_site: Some((latitude_deg: 0.0, longitude_deg: 0.0)),",
            1,
        );
    match ParSimCase::from_ron_str(&text, "x.ron") {
        Err(e) => {
            assert_eq!(e.field(), Some("initial.range_m"));
            assert!(e.location().and_then(|l| l.line).is_some());
        }
        Ok(_) => panic!("accepted range_m with launch_site"),
    }
    let text = base.replacen("range_m: 0.0,", "range_m: 0.0, heading_deg: 360.0,", 1);
    match ParSimCase::from_ron_str(&text, "x.ron") {
        Err(e) => assert_eq!(e.field(), Some("initial.heading_deg")),
        Ok(_) => panic!("accepted heading 360"),
    }
}

/// examples/stratos3_wind.ron: below the drogue's deployment the body follows the air (its
/// velocity relaxes to the wind's within seconds, against a two-minute descent), so the wind
/// moves the landing point, relative to the deployment point, by about the time integral of the
/// wind met below it: within 10 % of that shift (the remainder is the relaxation lag).
#[test]
fn the_wind_example_drifts_by_the_integral_of_its_wind() {
    let case = example("stratos3_wind.ron");
    let out = run(&case);
    let Some(deploy) = out.summary().stages[0].deploy else {
        panic!("drogue not deployed")
    };
    let t = column(&out, "time_s");
    let wn = column(&out, "wind_north_m_s");
    let we = column(&out, "wind_east_m_s");
    let (mut dn, mut de) = (0.0, 0.0);
    for i in 1..t.len() {
        if t[i - 1] >= deploy.time_s {
            let h = t[i] - t[i - 1];
            dn += 0.5 * h * (wn[i] + wn[i - 1]);
            de += 0.5 * h * (we[i] + we[i - 1]);
        }
    }
    let mut calm = case.clone();
    calm.wind = edl_atmos::WindProfile::None;
    let still = run(&calm);
    let Some(still_deploy) = still.summary().stages[0].deploy else {
        panic!("drogue not deployed")
    };
    let (a, b) = (&out.summary().landing, &still.summary().landing);
    let sn = (a.north_m - deploy.north_m) - (b.north_m - still_deploy.north_m);
    let se = (a.east_m - deploy.east_m) - (b.east_m - still_deploy.east_m);
    let shift = dn.hypot(de);
    assert!(shift > 300.0, "{shift}");
    assert!(
        (sn - dn).hypot(se - de) < 0.1 * shift,
        "landing shift ({sn}, {se}) m vs wind integral ({dn}, {de}) m"
    );
    // the drift and bearing are those of the north/east coordinates
    assert!((a.drift_m - a.north_m.hypot(a.east_m)).abs() < 1e-6 * a.drift_m);
    let bearing = a.east_m.atan2(a.north_m).to_degrees().rem_euclid(360.0);
    assert!(
        (a.bearing_deg - bearing).abs() < 1e-9,
        "{} vs {bearing}",
        a.bearing_deg
    );
}

/// Wind errors from edl-atmos name `wind.<field>` (and `wind_perturbation.<field>`) with the
/// line of the case file.
#[test]
fn wind_errors_name_the_field_and_line() {
    let example = std::fs::read_to_string(common::root().join("examples/stratos3_wind.ron"))
        .unwrap_or_default();
    let sounding = "wind: Sounding(path: \"soundings/el_arenosillo.txt\"),";
    assert!(example.contains(sounding), "the example's wind changed");
    let base = example.replacen(
        sounding,
        "wind: Table(\n        altitude_m: [0.0, 1000.0, 3000.0, 6000.0],\n        \
         north_m_s: [-1.0, -2.0, -3.0, -4.0],\n        east_m_s:   [4.9, 8.0, 12.0, 18.0],\n    ),",
        1,
    );
    let cases = [
        (
            "altitude_m: [0.0, 1000.0, 3000.0,",
            "altitude_m: [0.0, 1000.0, 900.0,",
            "wind.altitude_m[2]",
        ),
        (
            "east_m_s:   [4.9,",
            "east_m_s:   [4000.0,",
            "wind.east_m_s[0]",
        ),
        (
            "    launch_site:",
            "    wind_perturbation: (speed_factor: -1.0),\n    launch_site:",
            "wind_perturbation.speed_factor",
        ),
    ];
    for (from, to, field) in cases {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        match ParSimCase::from_ron_str(&text, "w.ron") {
            Err(e) => {
                assert_eq!(e.field(), Some(field), "{e}");
                // the line of the field's own key (`altitude_m`, `east_m_s`, `speed_factor`)
                let key = field.rsplit('.').next().unwrap_or(field);
                let key = key.split('[').next().unwrap_or(key);
                let line = e.location().and_then(|l| l.line).unwrap_or(0);
                let text_line = text.lines().nth(line.saturating_sub(1)).unwrap_or("");
                assert!(text_line.contains(key), "{e}: line {line} is {text_line:?}");
            }
            Ok(_) => panic!("accepted {to}"),
        }
    }
}
