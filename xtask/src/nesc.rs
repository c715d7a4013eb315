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
//! The cases, their gates, NASA's files, the derived quantities (east and north position,
//! downrange, the attitude's rotation angle) and the comparison grid are edl-validation's
//! ([`edl_validation::nesc`]), which the NESC tests of edl-tumsim and edl-parsim assert too;
//! this module runs the cases, builds the report's rows and draws the plots.

use std::path::Path;

use anyhow::{Result, bail};
use edl_validation::nesc::{
    CASES, Case, GRID_POINTS, Grid, Quantity, Sample, Simulator, difference_series, max_difference,
    on_grid, read_sim,
};

use crate::manifest::{Engine, run_file};
use crate::model::{CaseResult, Check, Plot, Section, num};
use crate::plot::{Panel, Series, render, thin};

/// edl's samples of the case file: latitude, longitude and altitude from either simulator;
/// attitude and body rates from TumSim (ParSim's point mass has none: NaN, never gated).
fn edl_samples(simulator: Simulator, case_path: &Path) -> Result<Vec<Sample>> {
    let engine = match simulator {
        Simulator::TumSim => Engine::TumSim,
        Simulator::ParSim => Engine::ParSim,
    };
    let run = run_file(engine, case_path, &[])?;
    let samples = edl_validation::nesc::edl_samples(
        |name| run.column(name).ok().map(<[f64]>::to_vec),
        simulator == Simulator::TumSim,
    )?;
    Ok(samples)
}

/// Runs entry `index` of [`CASES`].
pub fn run(index: usize, root: &Path, nesc_dir: Option<&Path>) -> CaseResult {
    let Some(case) = CASES.get(index) else {
        return CaseResult::default();
    };
    let number = case.number;
    let file = case.file();
    let (title, short, simulator) = match case.simulator {
        Simulator::TumSim => (
            format!("NESC check-case {number}: {}", case.title),
            format!("NESC case {number}"),
            String::new(),
        ),
        Simulator::ParSim => (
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
        let ci = edl_validation::data_set::ci();
        let reason = "set EDL_NESC_DIR to the folder of the NESC check-case CSVs";
        for gate in case.gates {
            let tolerance = match gate.tolerance {
                Some(t) => crate::model::Tolerance::Max(t),
                None => crate::model::Tolerance::None,
            };
            let q = gate.quantity;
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

fn compare(case: &Case, case_path: &Path, dir: &Path, section: &mut Section) -> Result<Vec<Plot>> {
    let n = case.number;
    let sim4 = read_sim(dir, n, 4)?;
    let sim5 = read_sim(dir, n, 5)?;
    if !case_path.is_file() {
        bail!("case file {} is missing", case_path.display());
    }
    let edl = on_grid(edl_samples(case.simulator, case_path)?);
    if edl.len() != GRID_POINTS {
        section.checks.push(Check::failed_run(
            "comparison times covered",
            &format!(
                "edl's output hits {} of the 301 comparison times (0.1 s grid)",
                edl.len()
            ),
        ));
    }
    for gate in case.gates {
        let (q, tol, g4, g5) = (&gate.quantity, &gate.tolerance, &gate.sim4, &gate.sim5);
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
        .any(|g| g.tolerance.is_none() || !g.sim4 || !g.sim5);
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
    case: &Case,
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
        let panels: Vec<Panel> = case.gates.iter().map(|g| diff_panel(g.quantity)).collect();
        let file = format!("{}_difference.svg", case.id().replace('_', ""));
        out.push(Plot {
            file: file.clone(),
            svg: render(&panels, 1000, 300)?,
        });
        section.plots.push((
            file,
            format!(
                "NESC case {n}{}: differences of the compared quantities, log scale",
                if case.simulator == Simulator::ParSim {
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
