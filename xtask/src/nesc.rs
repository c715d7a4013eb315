//! NASA NESC 6-DOF atmospheric check-cases (NASA/TM-2015-218675) against edl-tumsim and
//! edl-parsim.
//!
//! The case files are `validation/cases/nesc_NN.ron` (TumSim) and `nesc_NN_parsim.ron`
//! (ParSim's 3DOF point mass, cases 6 and 7: a sphere whose only aerodynamic force is drag
//! along the air-relative velocity flies the same trajectory whatever its attitude); the
//! reference time histories are NASA's CSVs under `EDL_NESC_DIR` (English units, converted
//! here: 1 ft = 0.3048 m). edl's output is compared at the reference's time points, every
//! 0.1 s over 0–30 s, with SIM 4 and SIM 5 (SIM 5's float32 time stamps are rounded to 1 ms
//! before matching; edl writes a row every 0.1 s, so no interpolation is needed). A ParSim run
//! goes on to the ground; only its rows within the reference's 0–30 s are compared. Gates
//! from issue 5: case 1 altitude and east position within 1 mm (SIM 4 and SIM 5); case 2
//! attitude (rotation angle between the two attitudes) within 0.01° and each body rate within
//! 0.005 °/s (SIM 4 and SIM 5); cases 6 and 7 altitude within 5 mm of SIM 5; cases 9 and 10
//! altitude and downrange within 1 cm of SIM 5. Issue 13 gates ParSim's cases 6 and 7 as
//! TumSim's, altitude within 5 mm of SIM 5, and adds the position (east and north, in metres,
//! below) at the same 5 mm.
//!
//! Derived quantities, computed the same way for edl and for NASA's data:
//! - east position: the ECEF y coordinate of the geodetic (latitude, longitude, altitude) on
//!   WGS-84 (the start is at latitude 0, longitude 0, so y is the eastward displacement);
//! - north position (ParSim's cases 6 and 7): a(1 − e²)·φ, the meridian arc of the latitude
//!   as for case 10's downrange (a sphere dropped on the equator stays on it by symmetry, so
//!   the row checks that nothing moves it north or south);
//! - downrange (case 9, eastward): a·λ, the arc along the equator (a = 6 378 137 m);
//! - downrange (case 10, northward): a(1 − e²)·φ, the meridian arc with the radius of curvature
//!   at the equator (over the 0.1° flown the difference to the exact arc is far below 1 µm in
//!   a difference of two trajectories).

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Result, bail};
use edl_core::geodesy::{Ellipsoid, Geodetic};
use edl_core::rotation::{Euler321, quaternion_ned_from_body, rotation_angle_between};

use crate::manifest::{Engine, run_file};
use crate::model::{CaseResult, Check, Plot, Section, num};
use crate::plot::{Panel, Series, render, thin};
use crate::util::{NumericCsv, read_csv_numeric};

const FT: f64 = 0.3048;

/// A compared quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Quantity {
    Altitude,
    East,
    DownrangeEast,
    DownrangeNorth,
    North,
    Attitude,
    P,
    Q,
    R,
    Latitude,
    Longitude,
}

impl Quantity {
    fn name(self) -> &'static str {
        match self {
            Quantity::Altitude => "altitude",
            Quantity::East => "east position",
            Quantity::DownrangeEast => "downrange (east)",
            Quantity::DownrangeNorth => "downrange (north)",
            Quantity::North => "north position",
            Quantity::Attitude => "attitude (rotation angle)",
            Quantity::P => "body rate p",
            Quantity::Q => "body rate q",
            Quantity::R => "body rate r",
            Quantity::Latitude => "latitude",
            Quantity::Longitude => "longitude",
        }
    }
    fn unit(self) -> &'static str {
        match self {
            Quantity::Altitude
            | Quantity::East
            | Quantity::DownrangeEast
            | Quantity::DownrangeNorth
            | Quantity::North => "m",
            Quantity::Attitude | Quantity::Latitude | Quantity::Longitude => "deg",
            Quantity::P | Quantity::Q | Quantity::R => "deg/s",
        }
    }
}

/// How a quantity is gated in a case: (quantity, tolerance, gated against SIM 4, SIM 5).
type Gate = (Quantity, Option<f64>, bool, bool);

/// One check-case flown by one simulator.
#[derive(Debug)]
pub struct NescCase {
    /// Case number.
    pub number: u32,
    /// The simulator: its case file is `validation/cases/nesc_NN.ron` (TumSim) or
    /// `nesc_NN_parsim.ron` (ParSim).
    engine: Engine,
    title: &'static str,
    gates: &'static [Gate],
}

impl NescCase {
    /// The case file, relative to the workspace root.
    fn file(&self) -> String {
        match self.engine {
            Engine::TumSim => format!("validation/cases/nesc_{:02}.ron", self.number),
            Engine::ParSim => format!("validation/cases/nesc_{:02}_parsim.ron", self.number),
        }
    }

    /// The section id (also the prefix of its plot).
    fn id(&self) -> String {
        match self.engine {
            Engine::TumSim => format!("nesc_{:02}", self.number),
            Engine::ParSim => format!("nesc_{:02}_parsim", self.number),
        }
    }
}

/// Position gates of ParSim's cases 6 and 7 (issue 13): altitude, east and north within 5 mm
/// of SIM 5.
const PARSIM_POSITION: &[Gate] = &[
    (Quantity::Altitude, Some(5e-3), false, true),
    (Quantity::East, Some(5e-3), false, true),
    (Quantity::North, Some(5e-3), false, true),
];

/// The six cases of the data set flown by TumSim, and cases 6 and 7 flown by ParSim.
pub const CASES: [NescCase; 8] = [
    NescCase {
        number: 1,
        engine: Engine::TumSim,
        title: "dragless sphere",
        gates: &[
            (Quantity::Altitude, Some(1e-3), true, true),
            (Quantity::East, Some(1e-3), true, true),
        ],
    },
    NescCase {
        number: 2,
        engine: Engine::TumSim,
        title: "tumbling brick, no aerodynamics",
        gates: &[
            (Quantity::Attitude, Some(0.01), true, true),
            (Quantity::P, Some(0.005), true, true),
            (Quantity::Q, Some(0.005), true, true),
            (Quantity::R, Some(0.005), true, true),
            (Quantity::Altitude, None, false, false),
            (Quantity::Latitude, None, false, false),
            (Quantity::Longitude, None, false, false),
        ],
    },
    NescCase {
        number: 6,
        engine: Engine::TumSim,
        title: "sphere with drag",
        gates: &[(Quantity::Altitude, Some(5e-3), false, true)],
    },
    NescCase {
        number: 7,
        engine: Engine::TumSim,
        title: "sphere with drag, steady wind",
        gates: &[(Quantity::Altitude, Some(5e-3), false, true)],
    },
    NescCase {
        number: 9,
        engine: Engine::TumSim,
        title: "eastward cannonball",
        gates: &[
            (Quantity::Altitude, Some(1e-2), false, true),
            (Quantity::DownrangeEast, Some(1e-2), false, true),
        ],
    },
    NescCase {
        number: 10,
        engine: Engine::TumSim,
        title: "northward cannonball",
        gates: &[
            (Quantity::Altitude, Some(1e-2), false, true),
            (Quantity::DownrangeNorth, Some(1e-2), false, true),
        ],
    },
    NescCase {
        number: 6,
        engine: Engine::ParSim,
        title: "sphere with drag",
        gates: PARSIM_POSITION,
    },
    NescCase {
        number: 7,
        engine: Engine::ParSim,
        title: "sphere with drag, steady wind",
        gates: PARSIM_POSITION,
    },
];

/// One sample of a trajectory, SI except angles in degrees.
#[derive(Clone, Copy, Debug)]
struct Sample {
    t: f64,
    lat_deg: f64,
    lon_deg: f64,
    alt_m: f64,
    euler_deg: [f64; 3], // yaw, pitch, roll
    rates_deg_s: [f64; 3],
}

impl Sample {
    fn value(&self, q: Quantity) -> f64 {
        let wgs = Ellipsoid::WGS84;
        match q {
            Quantity::Altitude => self.alt_m,
            Quantity::East => {
                let g = Geodetic {
                    latitude_rad: self.lat_deg.to_radians(),
                    longitude_rad: self.lon_deg.to_radians(),
                    height_m: self.alt_m,
                };
                wgs.geodetic_to_ecef(&g)[1]
            }
            Quantity::DownrangeEast => wgs.semi_major_axis_m * self.lon_deg.to_radians(),
            Quantity::DownrangeNorth | Quantity::North => {
                let e2 = wgs.flattening * (2.0 - wgs.flattening);
                wgs.semi_major_axis_m * (1.0 - e2) * self.lat_deg.to_radians()
            }
            Quantity::P => self.rates_deg_s[0],
            Quantity::Q => self.rates_deg_s[1],
            Quantity::R => self.rates_deg_s[2],
            Quantity::Latitude => self.lat_deg,
            Quantity::Longitude => self.lon_deg,
            Quantity::Attitude => 0.0,
        }
    }
}

/// |a − b| for quantity q (the rotation angle for the attitude).
fn difference(q: Quantity, a: &Sample, b: &Sample) -> f64 {
    match q {
        Quantity::Attitude => {
            let qa = quaternion_ned_from_body(&euler(a));
            let qb = quaternion_ned_from_body(&euler(b));
            rotation_angle_between(&qa, &qb).to_degrees()
        }
        _ => (a.value(q) - b.value(q)).abs(),
    }
}

fn euler(s: &Sample) -> Euler321 {
    let [y, p, r] = s.euler_deg;
    Euler321 {
        yaw_rad: y.to_radians(),
        pitch_rad: p.to_radians(),
        roll_rad: r.to_radians(),
    }
}

/// Samples keyed by time in milliseconds, only on the 0.1 s grid from 0 to 30 s.
type Grid = BTreeMap<i64, Sample>;

fn on_grid(samples: impl IntoIterator<Item = Sample>) -> Grid {
    let mut g = Grid::new();
    for s in samples {
        let ms = (s.t * 1000.0).round() as i64;
        if (0..=30_000).contains(&ms) && ms % 100 == 0 && ((ms as f64) / 1000.0 - s.t).abs() < 5e-4
        {
            g.entry(ms).or_insert(s);
        }
    }
    g
}

fn nasa_samples(csv: &NumericCsv) -> Result<Vec<Sample>> {
    let t = csv.column("time")?;
    let lat = csv.column("latitude_deg")?;
    let lon = csv.column("longitude_deg")?;
    let alt = csv.column("altitudeMsl_ft")?;
    let yaw = csv.column("eulerAngle_deg_Yaw")?;
    let pitch = csv.column("eulerAngle_deg_Pitch")?;
    let roll = csv.column("eulerAngle_deg_Roll")?;
    let p = csv.column("bodyAngularRateWrtEi_deg_s_Roll")?;
    let q = csv.column("bodyAngularRateWrtEi_deg_s_Pitch")?;
    let r = csv.column("bodyAngularRateWrtEi_deg_s_Yaw")?;
    Ok((0..csv.len())
        .map(|i| Sample {
            t: t[i],
            lat_deg: lat[i],
            lon_deg: lon[i],
            alt_m: alt[i] * FT,
            euler_deg: [yaw[i], pitch[i], roll[i]],
            rates_deg_s: [p[i], q[i], r[i]],
        })
        .collect())
}

/// edl's samples of the case file: latitude, longitude and altitude from either simulator;
/// attitude and body rates from TumSim (ParSim's point mass has none: NaN, never gated).
fn edl_samples(engine: Engine, case_path: &Path) -> Result<Vec<Sample>> {
    let run = run_file(engine, case_path, &[])?;
    let t = run.column("time_s")?;
    let col = |name: &str| -> Result<&[f64]> {
        let c = run.column(name)?;
        if c.len() != t.len() {
            bail!("edl output column `{name}` differs in length from `time_s`");
        }
        Ok(c)
    };
    let attitude = |name: &str| -> Result<Option<&[f64]>> {
        match engine {
            Engine::TumSim => col(name).map(Some),
            Engine::ParSim => Ok(None),
        }
    };
    let (lat, lon, alt) = (
        col("latitude_deg")?,
        col("longitude_deg")?,
        col("altitude_m")?,
    );
    let angles = [
        attitude("yaw_deg")?,
        attitude("pitch_deg")?,
        attitude("roll_deg")?,
    ];
    let rates = [
        attitude("p_deg_s")?,
        attitude("q_deg_s")?,
        attitude("r_deg_s")?,
    ];
    let at = |c: Option<&[f64]>, i: usize| c.map_or(f64::NAN, |c| c[i]);
    Ok((0..t.len())
        .map(|i| Sample {
            t: t[i],
            lat_deg: lat[i],
            lon_deg: lon[i],
            alt_m: alt[i],
            euler_deg: angles.map(|c| at(c, i)),
            rates_deg_s: rates.map(|c| at(c, i)),
        })
        .collect())
}

/// Largest difference over the common grid points, with its time; None if nothing matched.
fn max_difference(q: Quantity, a: &Grid, b: &Grid) -> Option<(f64, f64, usize)> {
    let mut worst: Option<(f64, f64)> = None;
    let mut n = 0;
    for (ms, sa) in a {
        if let Some(sb) = b.get(ms) {
            n += 1;
            let d = difference(q, sa, sb);
            let d = if d.is_nan() { f64::INFINITY } else { d };
            if worst.is_none_or(|(w, _)| d > w) {
                worst = Some((d, *ms as f64 / 1000.0));
            }
        }
    }
    worst.map(|(d, t)| (d, t, n))
}

fn difference_series(q: Quantity, a: &Grid, b: &Grid) -> Vec<(f64, f64)> {
    a.iter()
        .filter_map(|(ms, sa)| {
            b.get(ms)
                .map(|sb| (*ms as f64 / 1000.0, difference(q, sa, sb)))
        })
        .collect()
}

/// Runs entry `index` of [`CASES`].
pub fn run(index: usize, root: &Path, nesc_dir: Option<&Path>) -> CaseResult {
    let Some(case) = CASES.get(index) else {
        return CaseResult::default();
    };
    let number = case.number;
    let file = case.file();
    let (title, short, simulator) = match case.engine {
        Engine::TumSim => (
            format!("NESC check-case {number}: {}", case.title),
            format!("NESC case {number}"),
            String::new(),
        ),
        Engine::ParSim => (
            format!("NESC check-case {number}: {} (ParSim)", case.title),
            format!("NESC case {number} (ParSim)"),
            " ParSim's 3DOF point mass flies the check-case (the sphere's only aerodynamic force \
             is its drag along the air-relative velocity, so its attitude does not enter); its \
             run goes on to the ground and only its rows within the reference's 0–30 s are \
             compared. East position: the ECEF y coordinate on WGS-84; north position: the \
             meridian arc a(1 − e²)·φ."
                .to_string(),
        ),
    };
    let mut section = Section {
        id: case.id(),
        title,
        short,
        case_files: vec![file.clone()],
        source: "NASA/TM-2015-218675 (NESC-RP-12-00770), Atmospheric check-cases: the published \
                 time histories of NASA's simulators (SIM 4, SIM 5), read from `EDL_NESC_DIR`."
            .into(),
        description: format!(
            "edl's trajectory compared every 0.1 s over 0–30 s with SIM 4 and SIM 5; the error is \
             the largest difference over the 301 times.{simulator} {}",
            if number == 2 {
                "Attitude: the rotation angle between edl's attitude and NASA's (both built from \
                 the 3-2-1 Euler angles relative to local NED); rates: inertial body rates. \
                 The paper's TumSim validated against this case (section IV.v, Figs. 8–10, \
                 against JEOD/Trick) without publishing a tolerance."
            } else {
                ""
            }
        ),
        ..Section::default()
    };
    let Some(dir) = nesc_dir else {
        let ci = crate::util::ci();
        let reason = "set EDL_NESC_DIR to the folder of the NESC check-case CSVs";
        for (q, tol, _, _) in case.gates {
            let tolerance = match tol {
                Some(t) => crate::model::Tolerance::Max(*t),
                None => crate::model::Tolerance::None,
            };
            section
                .checks
                .push(Check::skipped(q.name(), &tolerance, q.unit(), reason, ci));
        }
        return CaseResult {
            sections: vec![section],
            plots: vec![],
        };
    };
    match compare(case, &root.join(&file), dir, &mut section) {
        Ok(plots) => CaseResult {
            sections: vec![section],
            plots,
        },
        Err(e) => {
            section.checks.push(Check::failed_run(
                "edl run and comparison",
                &format!("{e:#}"),
            ));
            CaseResult {
                sections: vec![section],
                plots: vec![],
            }
        }
    }
}

fn compare(
    case: &NescCase,
    case_path: &Path,
    dir: &Path,
    section: &mut Section,
) -> Result<Vec<Plot>> {
    let n = case.number;
    let sim = |s: u32| -> Result<Grid> {
        let path = dir.join(format!("case_{n:02}/Atmos_{n:02}_sim_{s:02}.csv"));
        Ok(on_grid(nasa_samples(&read_csv_numeric(&path)?)?))
    };
    let sim4 = sim(4)?;
    let sim5 = sim(5)?;
    if !case_path.is_file() {
        bail!("case file {} is missing", case_path.display());
    }
    let edl_all = edl_samples(case.engine, case_path)?;
    let edl = on_grid(edl_all.iter().copied());
    if edl.len() != 301 {
        section.checks.push(Check::failed_run(
            "comparison times covered",
            &format!(
                "edl's output hits {} of the 301 comparison times (0.1 s grid)",
                edl.len()
            ),
        ));
    }
    for (q, tol, g4, g5) in case.gates {
        let nasa = max_difference(*q, &sim4, &sim5);
        let nasa_note = nasa.map_or(String::new(), |(d, _, _)| {
            format!("SIM 4 vs SIM 5: {} {}", num(d), q.unit())
        });
        for (label, grid, gated) in [("SIM 4", &sim4, *g4), ("SIM 5", &sim5, *g5)] {
            let m = max_difference(*q, &edl, grid);
            let note = match m {
                Some((_, t, count)) => format!("worst at {} s, {count} times; {nasa_note}", num(t)),
                None => "no common times".into(),
            };
            let mut check = Check::metric(
                &format!("{}, max |edl − {label}|", q.name()),
                q.unit(),
                m.map(|(d, _, _)| d),
                label,
                if gated { *tol } else { None },
                &note,
            );
            check.group = Some(match (g4, g5) {
                (true, true) => format!("{}, max |Δ| to SIM 4 / SIM 5", q.name()),
                _ => format!("{}, max |Δ| to SIM 5", q.name()),
            });
            section.checks.push(check);
        }
    }
    let not_gated = case
        .gates
        .iter()
        .any(|(_, tol, g4, g5)| tol.is_none() || !g4 || !g5);
    if not_gated {
        section.notes.push(
            "Rows without a tolerance are shown for context: issue 5 gates only the quantities \
             and simulators listed in its validation section."
                .into(),
        );
    }
    plots(case, &edl, &sim4, &sim5, section)
}

fn plots(
    case: &NescCase,
    edl: &Grid,
    sim4: &Grid,
    sim5: &Grid,
    section: &mut Section,
) -> Result<Vec<Plot>> {
    let n = case.number;
    let mut out = Vec::new();
    let diff_panel = |q: Quantity| Panel {
        title: format!("case {n}: |Δ {}|", q.name()),
        x_label: "time [s]".into(),
        y_label: format!("|Δ| [{}]", q.unit()),
        log_y: true,
        series: vec![
            Series::line("edl − SIM 4", difference_series(q, edl, sim4)),
            Series::line("edl − SIM 5", difference_series(q, edl, sim5)),
            Series::line("SIM 4 − SIM 5", difference_series(q, sim4, sim5)),
        ],
    };
    if n == 2 {
        let names = ["yaw ψ", "pitch θ", "roll φ"];
        let rates = ["p (roll rate)", "q (pitch rate)", "r (yaw rate)"];
        let hist = |g: &Grid, f: &dyn Fn(&Sample) -> f64| -> Vec<(f64, f64)> {
            g.values().map(|s| (s.t.round_to_ms(), f(s))).collect()
        };
        let mut angle_panels = Vec::new();
        let mut rate_panels = Vec::new();
        let mut angle_diff = Vec::new();
        let mut rate_diff = Vec::new();
        for k in 0..3 {
            let e = move |s: &Sample| s.euler_deg[k];
            let r = move |s: &Sample| s.rates_deg_s[k];
            angle_panels.push(Panel {
                title: format!("NESC case 2: {}", names[k]),
                x_label: "time [s]".into(),
                y_label: "[deg]".into(),
                log_y: false,
                series: vec![
                    Series::line("edl", hist(edl, &e)),
                    Series::markers("SIM 4 (every 0.5 s)", thin(hist(sim4, &e), 61)),
                    Series::line("SIM 5", hist(sim5, &e)),
                ],
            });
            rate_panels.push(Panel {
                title: format!("NESC case 2: {}", rates[k]),
                x_label: "time [s]".into(),
                y_label: "[deg/s]".into(),
                log_y: false,
                series: vec![
                    Series::line("edl", hist(edl, &r)),
                    Series::markers("SIM 4 (every 0.5 s)", thin(hist(sim4, &r), 61)),
                    Series::line("SIM 5", hist(sim5, &r)),
                ],
            });
            let wrapped = |a: &Grid, b: &Grid| -> Vec<(f64, f64)> {
                a.iter()
                    .filter_map(|(ms, sa)| {
                        b.get(ms).map(|sb| {
                            (
                                *ms as f64 / 1000.0,
                                wrap_deg(sa.euler_deg[k] - sb.euler_deg[k]).abs(),
                            )
                        })
                    })
                    .collect()
            };
            angle_diff.push(Panel {
                title: format!("NESC case 2: |Δ {}| (wrapped to ±180°)", names[k]),
                x_label: "time [s]".into(),
                y_label: "|Δ| [deg]".into(),
                log_y: true,
                series: vec![
                    Series::line("edl − SIM 4", wrapped(edl, sim4)),
                    Series::line("edl − SIM 5", wrapped(edl, sim5)),
                    Series::line("SIM 4 − SIM 5", wrapped(sim4, sim5)),
                ],
            });
            rate_diff.push(diff_panel([Quantity::P, Quantity::Q, Quantity::R][k]));
        }
        angle_diff.push(diff_panel(Quantity::Attitude));
        let figures = [
            (
                "nesc02_euler.svg",
                angle_panels,
                "NESC case 2: Euler angles (3-2-1, relative to local NED), edl against SIM 4 and SIM 5",
            ),
            (
                "nesc02_rates.svg",
                rate_panels,
                "NESC case 2: inertial body rates, edl against SIM 4 and SIM 5",
            ),
            (
                "nesc02_euler_difference.svg",
                angle_diff,
                "NESC case 2: Euler-angle and attitude differences, log scale (like the paper's Fig. 9)",
            ),
            (
                "nesc02_rates_difference.svg",
                rate_diff,
                "NESC case 2: body-rate differences, log scale (like the paper's Fig. 10)",
            ),
            (
                "nesc02_position_difference.svg",
                vec![
                    diff_panel(Quantity::Altitude),
                    diff_panel(Quantity::Latitude),
                    diff_panel(Quantity::Longitude),
                ],
                "NESC case 2: altitude, latitude and longitude differences, log scale (like the paper's Fig. 8)",
            ),
        ];
        for (file, panels, caption) in figures {
            out.push(Plot {
                file: file.to_string(),
                svg: render(&panels, 1000, 300)?,
            });
            section.plots.push((file.to_string(), caption.to_string()));
        }
    } else {
        let panels: Vec<Panel> = case
            .gates
            .iter()
            .map(|(q, _, _, _)| diff_panel(*q))
            .collect();
        let file = format!("{}_difference.svg", case.id().replace('_', ""));
        out.push(Plot {
            file: file.clone(),
            svg: render(&panels, 1000, 300)?,
        });
        section.plots.push((
            file,
            format!(
                "NESC case {n}{}: differences of the compared quantities, log scale",
                if case.engine == Engine::ParSim {
                    " (ParSim)"
                } else {
                    ""
                }
            ),
        ));
    }
    Ok(out)
}

fn wrap_deg(d: f64) -> f64 {
    let w = (d + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 { 180.0 } else { w }
}

trait RoundMs {
    fn round_to_ms(self) -> f64;
}

impl RoundMs for f64 {
    fn round_to_ms(self) -> f64 {
        (self * 1000.0).round() / 1000.0
    }
}
