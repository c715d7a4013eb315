//! ParSim against TumSim on the same descent (issue 13, "Validation"): Stratos III from apogee
//! (the initial state, mass, canopies and deployment altitudes of
//! `examples/stratos3_alpha0.ron`) with a point-mass drag body, drogue and main as `Instant`
//! stages triggered by `AltitudeBelow` with no delay, in the sounding wind of
//! `examples/soundings/el_arenosillo.txt` (and in a wind table, and in still air), over the
//! rotating WGS-84 Earth with J2 gravity and over the paper's non-rotating sphere.
//!
//! TumSim has no parachutes. A canopy that opens instantly and whose drag acts along the
//! air-relative velocity adds its C_D·S to the body's, so each phase is a TumSim run with a
//! `Drag` aero model of the phase's total drag area (body; body + drogue; body + drogue + main:
//! the drogue is not released), stopped at the next deployment altitude
//! (`stop.stop_altitude_m`); the next run starts from the previous one's end state (geodetic
//! latitude, longitude, altitude and the Earth-relative NED velocity). A drag-only body has no
//! moment, so its attitude never enters the translation. Each TumSim run starts at t = 0 with
//! its inertial frame coinciding with the Earth-fixed one, i.e. rotated about the polar axis by
//! ω·t₁ from the inertial frame of ParSim's single run (t₁ the deployment time). That is the same
//! motion: gravity (J2 is zonal), the ellipsoid, the atmosphere and the wind (a function of
//! altitude, in local north/east axes) are all symmetric about the axis and fixed to the Earth,
//! so the equations of motion in Earth-fixed coordinates do not depend on the clock. TumSim's
//! landing time is the sum of its segments' durations.
//!
//! Both sides at tight tolerances (ParSim Dopri5 rtol 1e-12, TumSim DOP853 rtol 1e-12; event
//! location to 1e-10 s in both). Gate (issue 13): landing points within 0.1 m of each other
//! (the distance between the two points on the reference surface, from their geodetic
//! latitude and longitude) and landing times within 1e-3 s. The deployment points are printed
//! beside (`--nocapture`).

mod common;

use edl_core::geodesy::{Ellipsoid, Geodetic};
use edl_parsim::ParSimCase;
use serde_json::Value;

/// El Arenosillo (INTA launch site, Huelva), the release point.
const SITE: (f64, f64) = (37.1, -6.73);

/// A wind table over altitude (north, east components), westerlies of the launch area's
/// range; ParSim and TumSim read it alike through `edl_atmos::WindProfile`.
const WIND_TABLE: &str = "Table(
        altitude_m: [0.0, 500.0, 1500.0, 3000.0, 6000.0, 10000.0, 15000.0, 20000.0, 30000.0],
        north_m_s: [1.0, 2.0, 2.5, 3.0, 4.0, 6.0, 5.0, 2.0, -1.0],
        east_m_s: [4.0, 6.0, 8.0, 11.0, 16.0, 24.0, 20.0, 8.0, 3.0],
    )";

/// The example sounding of El Arenosillo (University of Wyoming TEXT:LIST; constructed, see
/// examples/soundings/), by its absolute path: both runs read it through the same
/// `edl_atmos::WindProfile::Sounding`.
fn wind_sounding() -> String {
    let path = common::root().join("examples/soundings/el_arenosillo.txt");
    format!("Sounding(path: {:?})", path.display().to_string())
}

/// One Earth model as each simulator spells it, and the reference surface of its latitudes.
struct Earth {
    name: &'static str,
    parsim: &'static str,
    tumsim: &'static str,
    surface: Ellipsoid,
}

fn earths() -> [Earth; 2] {
    [
        Earth {
            name: "rotating WGS-84, J2",
            parsim: "(model: Wgs84, gravity: J2(mu_m3_s2: 3.986004418e14, j2: 1.08262982e-3, radius_m: 6378137.0))",
            tumsim: "earth: Wgs84, gravity: J2(mu_m3_s2: 3.986004418e14, j2: 1.08262982e-3, radius_m: 6378137.0)",
            surface: Ellipsoid::WGS84,
        },
        Earth {
            name: "non-rotating sphere, μ/r²",
            parsim: "(model: Spherical, radius_m: 6371000.0, mu_m3_s2: 3.986004418e14)",
            tumsim: "earth: Spherical(radius_m: 6371000.0, rotation_rad_s: 0.0), gravity: PointMass(mu_m3_s2: 3.986004418e14)",
            surface: Ellipsoid::sphere(6_371_000.0),
        },
    ]
}

/// The body's C_D on π d²/4 (d = 0.278 m): a point-mass drag body.
const BODY_CD: f64 = 0.5;

fn parsim_case(earth: &Earth, wind: &str) -> ParSimCase {
    let text = format!(
        "ParSimCase(
    name: \"Stratos III from apogee, point-mass drag body\",
    earth: {},
    atmosphere: Us76,
    wind: {wind},
    initial: (altitude_m: 100000.0, range_m: 0.0, speed_m_s: 340.0, flight_path_angle_deg: 0.0,
              latitude_deg: {:?}, longitude_deg: {:?}, heading_deg: 90.0),
    body: (mass_kg: 16.0, diameter_m: 0.278, nose_radius_m: 0.015, drag: Constant(cd: {BODY_CD:?})),
    stages: [
        (name: \"drogue\", area_m2: 0.2, cd0: 0.2943, trigger: AltitudeBelow(altitude_m: 4000.0),
         delay_s: 0.0, inflation: Instant),
        (name: \"main\", area_m2: 2.0, cd0: 0.65, trigger: AltitudeBelow(altitude_m: 1000.0),
         delay_s: 0.0, inflation: Instant),
    ],
    integration: (rtol: 1e-12, atol: 1e-9, output_step_s: 1.0),
)",
        earth.parsim, SITE.0, SITE.1
    );
    ParSimCase::from_ron_str(&text, "against_tumsim.ron").unwrap_or_else(|e| panic!("{e}"))
}

/// The start of a TumSim segment: latitude, longitude (deg), altitude (m), NED velocity (m/s).
#[derive(Clone, Copy, Debug)]
struct State {
    lat_deg: f64,
    lon_deg: f64,
    alt_m: f64,
    ned: [f64; 3],
}

/// Runs one TumSim segment with drag area `cds` from `s` until `stop_m` (the ground when
/// `None`); returns its end state and duration.
fn segment(earth: &Earth, wind: &str, s: State, cds: f64, stop_m: Option<f64>) -> (State, f64) {
    let stop = stop_m.map_or_else(String::new, |h| format!(", stop_altitude_m: {h:?}"));
    let text = format!(
        "TumSimCase(
    {},
    atmosphere: Us76,
    wind: {wind},
    body: (mass_kg: 16.0, inertia_kg_m2: (ixx: 1.0, iyy: 1.0, izz: 1.0)),
    aero: Drag(reference_area_m2: {cds:?}, cd: Constant(1.0)),
    initial: (latitude_deg: {:?}, longitude_deg: {:?}, altitude_m: {:?},
              velocity_north_m_s: {:?}, velocity_east_m_s: {:?}, velocity_down_m_s: {:?}),
    stop: (end_time_s: 5000.0, ground_altitude_m: 0.0{stop}),
    integrator: Dop853(rtol: 1e-12, atol: 1e-9),
    output: (output_step_s: 10.0),
)",
        earth.tumsim, s.lat_deg, s.lon_deg, s.alt_m, s.ned[0], s.ned[1], s.ned[2]
    );
    let case = edl_tumsim::TumSimCase::from_ron_str(&text, "segment.ron")
        .unwrap_or_else(|e| panic!("{e}"));
    let out = edl_tumsim::run(&case).unwrap_or_else(|e| panic!("{e}"));
    let end = &out.summary().end;
    (
        State {
            lat_deg: end.latitude_deg,
            lon_deg: end.longitude_deg,
            alt_m: end.altitude_m,
            ned: end.velocity_ned_m_s,
        },
        end.time_s,
    )
}

fn number(v: &Value, path: &str) -> f64 {
    let mut at = v;
    for key in path.split('.') {
        at = match key.split_once('[') {
            Some((k, i)) => &at[k][i.trim_end_matches(']').parse::<usize>().unwrap_or(0)],
            None => &at[key],
        };
    }
    at.as_f64()
        .unwrap_or_else(|| panic!("summary.json has no number `{path}`"))
}

/// Distance between two points given by geodetic latitude and longitude on `surface` (the
/// chord between their positions on it: equal to the arc to 1e-12 relative at 0.1 m).
fn distance(surface: &Ellipsoid, a: (f64, f64), b: (f64, f64)) -> f64 {
    let p = |(lat, lon): (f64, f64)| {
        surface.geodetic_to_ecef(&Geodetic {
            latitude_rad: f64::to_radians(lat),
            longitude_rad: f64::to_radians(lon),
            height_m: 0.0,
        })
    };
    (p(a) - p(b)).norm()
}

/// ParSim's landing and deployments against the chained TumSim runs.
fn compare(earth: &Earth, wind: &str) {
    let case = parsim_case(earth, wind);
    let out = edl_parsim::run(&case).unwrap_or_else(|e| panic!("{e}"));
    let summary = serde_json::to_value(out.summary()).unwrap_or(Value::Null);

    // The phases: (drag area C_D·S, the altitude at which the phase ends).
    let body = BODY_CD * case.body.area_m2();
    let drogue = case.stages[0].cd0 * case.stages[0].nominal_area_m2();
    let main = case.stages[1].cd0 * case.stages[1].nominal_area_m2();
    let phases = [
        (body, Some(4000.0)),
        (body + drogue, Some(1000.0)),
        (body + drogue + main, None),
    ];
    let v0 = case.initial.speed_m_s;
    let mut state = State {
        lat_deg: SITE.0,
        lon_deg: SITE.1,
        alt_m: case.initial.altitude_m,
        ned: [0.0, v0, 0.0], // heading 90°, flight-path angle 0
    };
    let mut time = 0.0;
    for (k, (cds, stop)) in phases.into_iter().enumerate() {
        let (end, dt) = segment(earth, wind, state, cds, stop);
        time += dt;
        state = end;
        let at = match k {
            0 => "stages[0].deploy",
            1 => "stages[1].deploy",
            _ => "landing",
        };
        let ours = (
            number(&summary, &format!("{at}.latitude_deg")),
            number(&summary, &format!("{at}.longitude_deg")),
        );
        let t_ours = number(&summary, &format!("{at}.time_s"));
        let d = distance(&earth.surface, ours, (state.lat_deg, state.lon_deg));
        println!(
            "{} ({}): ParSim {at} at {t_ours:.6} s, TumSim chain at {time:.6} s (Δt {:+.3e} s), {d:.3e} m apart",
            earth.name,
            match wind {
                "None" => "no wind",
                w if w.starts_with("Table") => "wind table",
                _ => "sounding wind",
            },
            t_ours - time
        );
        if k == 2 {
            assert!(d < 0.1, "{}: landing points {d} m apart", earth.name);
            assert!(
                (t_ours - time).abs() < 1e-3,
                "{}: landing times {t_ours} s and {time} s",
                earth.name
            );
        }
    }
    // The chain really drifted: the landing is kilometres east of the release point.
    let drift = number(&summary, "landing.drift_m");
    println!("{}: drift {drift:.1} m", earth.name);
    if wind != "None" {
        assert!(number(&summary, "landing.east_m") > 1000.0);
    }
}

/// The descent is the example's: its initial state, mass, body size, canopies and deployment
/// altitudes (only the body's drag, the opening model and the Earth are changed).
#[test]
fn the_case_is_stratos_iii_from_apogee() {
    let ex = common::example("stratos3_alpha0.ron");
    let c = parsim_case(&earths()[0], WIND_TABLE);
    assert_eq!(c.initial.altitude_m, ex.initial.altitude_m);
    assert_eq!(c.initial.speed_m_s, ex.initial.speed_m_s);
    assert_eq!(
        c.initial.flight_path_angle_deg,
        ex.initial.flight_path_angle_deg
    );
    assert_eq!(c.body.mass_kg, ex.body.mass_kg);
    assert_eq!(c.body.area_m2(), ex.body.area_m2());
    for (a, b) in c.stages.iter().zip(&ex.stages) {
        assert_eq!(
            (a.nominal_area_m2(), a.cd0, &a.trigger, a.delay_s),
            (b.nominal_area_m2(), b.cd0, &b.trigger, b.delay_s)
        );
    }
}

#[test]
fn landing_on_the_rotating_wgs84_earth_in_a_sounding_wind() {
    compare(&earths()[0], &wind_sounding());
}

#[test]
fn landing_on_the_non_rotating_sphere_in_a_sounding_wind() {
    compare(&earths()[1], &wind_sounding());
}

#[test]
fn landing_on_the_rotating_wgs84_earth_in_a_wind_table() {
    compare(&earths()[0], WIND_TABLE);
}

#[test]
fn landing_on_the_rotating_wgs84_earth_in_still_air() {
    compare(&earths()[0], "None");
}
