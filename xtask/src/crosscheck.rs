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
//! location to 1e-10 s in both). Gates (issue 13): landing points within 0.1 m of each other
//! (the chord between the two points on the reference surface, from their geodetic latitude
//! and longitude: equal to the arc to 1e-12 relative at 0.1 m) and landing times within
//! 1e-3 s, and the same gates on both deployment points. The two codes share the atmosphere, wind and gravity models, so the rows are
//! consistency checks (counted apart from the reference comparisons): they test the 3DOF
//! formulation (ECI point mass, drag along −v_air, deployment events) against the 6DOF one
//! (quaternion attitude, body-axis forces, DOP853), not the models both use.

use std::path::Path;

use anyhow::{Context, Result};
use edl_core::geodesy::{Ellipsoid, Geodetic};
use edl_parsim::ParSimCase;
use serde_json::Value;

use crate::model::{CaseResult, Category, Check, Section};

/// The release point (El Arenosillo, INTA launch site, Huelva).
const SITE: (f64, f64) = (37.1, -6.73);

/// The body's C_D on π d²/4 (d = 0.278 m): a point-mass drag body.
const BODY_CD: f64 = 0.5;

/// Gate on the distance between the landing points \[m\] (issue 13).
const LANDING_DISTANCE_M: f64 = 0.1;

/// Gate on the difference of the landing times \[s\] (issue 13).
const LANDING_TIME_S: f64 = 1e-3;

/// A wind table over altitude (north, east components), westerlies of the launch area's
/// range; ParSim and TumSim read it alike through `edl_atmos::WindProfile`.
const WIND_TABLE: &str = "Table(
        altitude_m: [0.0, 500.0, 1500.0, 3000.0, 6000.0, 10000.0, 15000.0, 20000.0, 30000.0],
        north_m_s: [1.0, 2.0, 2.5, 3.0, 4.0, 6.0, 5.0, 2.0, -1.0],
        east_m_s: [4.0, 6.0, 8.0, 11.0, 16.0, 24.0, 20.0, 8.0, 3.0],
    )";

/// One Earth model as each simulator spells it, and the reference surface of its latitudes.
pub struct Earth {
    name: &'static str,
    parsim: &'static str,
    tumsim: &'static str,
    surface: Ellipsoid,
}

/// The rotating WGS-84 Earth with J2 and the paper's non-rotating sphere.
pub fn earths() -> [Earth; 2] {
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

/// The winds compared: (label, the profile as a case file spells it).
pub fn winds(root: &Path) -> [(&'static str, String); 3] {
    let sounding = root.join("examples/soundings/el_arenosillo.txt");
    [
        (
            "sounding wind",
            format!("Sounding(path: {:?})", sounding.display().to_string()),
        ),
        ("wind table", WIND_TABLE.to_string()),
        ("still air", "None".to_string()),
    ]
}

/// The ParSim case of the comparison.
pub fn parsim_case(earth: &Earth, wind: &str) -> Result<ParSimCase> {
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
    Ok(ParSimCase::from_ron_str(
        &text,
        "parsim_against_tumsim.ron",
    )?)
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
fn segment(
    earth: &Earth,
    wind: &str,
    s: State,
    cds: f64,
    stop_m: Option<f64>,
) -> Result<(State, f64)> {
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
    let case = edl_tumsim::TumSimCase::from_ron_str(&text, "tumsim_segment.ron")?;
    let out = edl_tumsim::run(&case)?;
    let end = &out.summary().end;
    Ok((
        State {
            lat_deg: end.latitude_deg,
            lon_deg: end.longitude_deg,
            alt_m: end.altitude_m,
            ned: end.velocity_ned_m_s,
        },
        end.time_s,
    ))
}

/// A number of ParSim's summary by dotted path (`stages[1].deploy.time_s`).
fn number(v: &Value, path: &str) -> Result<f64> {
    crate::util::number_at(v, path)
        .with_context(|| format!("ParSim's summary has no number `{path}`"))
}

/// Distance between two points given by geodetic latitude and longitude on `surface` (the
/// chord between their positions on it).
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

/// One point of the comparison: a deployment or the landing.
#[derive(Clone, Debug)]
pub struct Point {
    /// `stages[0].deploy`, `stages[1].deploy` or `landing`.
    pub at: &'static str,
    /// ParSim's time \[s\].
    pub parsim_time_s: f64,
    /// The TumSim chain's time \[s\].
    pub tumsim_time_s: f64,
    /// Distance between the two points on the reference surface \[m\].
    pub distance_m: f64,
}

/// The comparison of one Earth and wind: deployments and landing, and ParSim's drift.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The deployments and the landing, in order.
    pub points: Vec<Point>,
    /// ParSim's landing distance from the release point \[m\].
    pub drift_m: f64,
    /// ParSim's landing east of the release point \[m\].
    pub east_m: f64,
}

/// ParSim's deployments and landing against the chained TumSim runs.
pub fn compare(earth: &Earth, wind: &str) -> Result<Comparison> {
    let case = parsim_case(earth, wind)?;
    let out = edl_parsim::run(&case)?;
    let summary = serde_json::to_value(out.summary())?;
    // The phases: (drag area C_D·S, the altitude at which the phase ends).
    let body = BODY_CD * case.body.area_m2();
    let drogue = case.stages[0].cd0 * case.stages[0].nominal_area_m2();
    let main = case.stages[1].cd0 * case.stages[1].nominal_area_m2();
    let phases = [
        ("stages[0].deploy", body, Some(4000.0)),
        ("stages[1].deploy", body + drogue, Some(1000.0)),
        ("landing", body + drogue + main, None),
    ];
    let v0 = case.initial.speed_m_s;
    let mut state = State {
        lat_deg: SITE.0,
        lon_deg: SITE.1,
        alt_m: case.initial.altitude_m,
        ned: [0.0, v0, 0.0], // heading 90°, flight-path angle 0
    };
    let mut time = 0.0;
    let mut points = Vec::new();
    for (at, cds, stop) in phases {
        let (end, dt) = segment(earth, wind, state, cds, stop)?;
        time += dt;
        state = end;
        let ours = (
            number(&summary, &format!("{at}.latitude_deg"))?,
            number(&summary, &format!("{at}.longitude_deg"))?,
        );
        points.push(Point {
            at,
            parsim_time_s: number(&summary, &format!("{at}.time_s"))?,
            tumsim_time_s: time,
            distance_m: distance(&earth.surface, ours, (state.lat_deg, state.lon_deg)),
        });
    }
    Ok(Comparison {
        points,
        drift_m: number(&summary, "landing.drift_m")?,
        east_m: number(&summary, "landing.east_m")?,
    })
}

/// The report's section: for each Earth and wind, the distance and time difference of both
/// deployments and the landing (all gated like the landing: 0.1 m, 1e-3 s), and ParSim's
/// drift.
pub fn run(root: &Path) -> CaseResult {
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    let configurations = [(0, 0), (1, 0), (0, 1), (0, 2)];
    let earths = earths();
    let winds = winds(root);
    for (e, w) in configurations {
        let (earth, (wind_label, wind)) = (&earths[e], &winds[w]);
        let label = format!("{}, {wind_label}", earth.name);
        match compare(earth, wind) {
            Ok(c) => {
                for p in &c.points {
                    let mut d = Check::metric(
                        &format!("{label}: {} distance ParSim–TumSim", p.at),
                        "m",
                        Some(p.distance_m),
                        "TumSim chain (DOP853, rtol 1e-12)",
                        Some(LANDING_DISTANCE_M),
                        "",
                    );
                    let mut t = Check::metric(
                        &format!("{label}: {} time |ParSim − TumSim|", p.at),
                        "s",
                        Some((p.parsim_time_s - p.tumsim_time_s).abs()),
                        "TumSim chain (DOP853, rtol 1e-12)",
                        Some(LANDING_TIME_S),
                        "",
                    );
                    for check in [&mut d, &mut t] {
                        check.category = Category::Consistency;
                        check.group = Some("ParSim against TumSim".into());
                    }
                    checks.push(d);
                    checks.push(t);
                }
                notes.push(format!(
                    "{label}: ParSim lands {} m from the release point ({} m east).",
                    crate::model::num(c.drift_m),
                    crate::model::num(c.east_m)
                ));
            }
            Err(e) => {
                let mut check = Check::failed_run(&format!("{label}: landing"), &format!("{e:#}"));
                check.category = Category::Consistency;
                checks.push(check);
            }
        }
    }
    CaseResult {
        sections: vec![Section {
            id: "parsim_tumsim".into(),
            title: "ParSim against TumSim: Stratos III from apogee in wind, landing point".into(),
            short: "ParSim vs TumSim".into(),
            case_files: vec!["xtask/src/crosscheck.rs (cases written in code)".into()],
            source: "edl's TumSim (6DOF, DOP853 at rtol 1e-12), one run per canopy phase with \
                     the phase's total drag area, chained by hand-over of the geodetic position \
                     and the Earth-relative velocity (a cross-code check: both codes share \
                     edl-atmos and edl-core's gravity)."
                .into(),
            description: "ParSim's single 3DOF run (Dopri5 at rtol 1e-12) with a point-mass \
                          drag body and instantly opening canopies, over two Earths and three \
                          winds; the distance between the landing points on the reference \
                          surface and the difference of the landing times are gated (0.1 m, \
                          1e-3 s; issue 13), and so are the two deployment points."
                .into(),
            checks,
            plots: Vec::new(),
            notes,
        }],
        plots: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The descent is the example's: its initial state, mass, body size, canopies and
    /// deployment altitudes (only the body's drag, the opening model and the Earth differ).
    #[test]
    fn the_case_is_stratos_iii_from_apogee() -> Result<()> {
        let root = crate::util::workspace_root();
        let ex = ParSimCase::from_path(&root.join("examples/stratos3_alpha0.ron"))?;
        let c = parsim_case(&earths()[0], WIND_TABLE)?;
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
        Ok(())
    }

    /// The gated configuration of the report that matters most (WGS-84 in the sounding wind):
    /// landing within 0.1 m and 1e-3 s of the TumSim chain, kilometres downwind.
    #[test]
    fn landing_on_the_rotating_wgs84_earth_in_a_sounding_wind() -> Result<()> {
        let root = crate::util::workspace_root();
        let c = compare(&earths()[0], &winds(&root)[0].1)?;
        let landing = c.points.last().context("no landing")?;
        println!("{c:?}");
        assert!(landing.distance_m < LANDING_DISTANCE_M, "{landing:?}");
        assert!(
            (landing.parsim_time_s - landing.tumsim_time_s).abs() < LANDING_TIME_S,
            "{landing:?}"
        );
        assert!(c.east_m > 1000.0, "drift {c:?}");
        Ok(())
    }
}
