//! The plots a case asks for ([`PlotSpec`]): trajectory (altitude, speed, forces), the load
//! around a deployment, the line tension at an opening on elastic lines, attitude, and ParSim
//! against TumSim; drawn with [`crate::plot`].
//!
//! The line tension's oscillation (tens of hertz) is finer than a case's output grid. With
//! `fine_output_s` the plot reruns the case over its opening only: from the trajectory sample
//! `before_s` before line stretch (its time, altitude, range, speed and flight-path angle as the
//! initial state, which fixes the motion of a 2-D run over a non-rotating sphere without wind:
//! the motion is the same, the reported latitude and longitude are not), with the same
//! integration tolerances, output every `fine_output_s`, the surface moved up to the altitude
//! the first run had `after_s` after line stretch (`ground_altitude_m`: the rerun ends there)
//! and no mass contingency runs. The rerun's line stretch is within the integration tolerance of
//! the first run's; the caption gives both.

use std::path::Path;

use anyhow::{Context, Result};

use super::run::{Run, run_file};
use super::schema::{CaseSpec, Engine, PlotSpec};
use crate::model::{Plot, num};
use crate::plot::{Panel, Series, render, thin};
use crate::reference::References;
use edl_core::interpolation::{Extrapolation, interpolate};

fn pairs(run: &Run, column: &str, scale: f64) -> Result<Vec<(f64, f64)>> {
    let t = run.time()?;
    let y = run.column(column)?;
    Ok(thin(
        t.iter().zip(y).map(|(t, y)| (*t, y * scale)).collect(),
        2000,
    ))
}

/// Force columns: every `*_N` column, body drag first, total last.
fn force_columns(run: &Run) -> Vec<String> {
    let mut cols: Vec<String> = run
        .columns
        .iter()
        .filter(|c| c.ends_with("_N") && run.series.contains_key(*c))
        .cloned()
        .collect();
    cols.sort_by_key(|c| match c.as_str() {
        "body_drag_N" => 0,
        "total_force_N" => 2,
        _ => 1,
    });
    cols
}

/// The plot `file` drawn from `panels` (1000 pixels wide, `panel_height` a panel), with its
/// caption.
fn plot(
    file: String,
    panels: &[Panel],
    panel_height: u32,
    caption: String,
) -> Result<(Plot, String)> {
    Ok((
        Plot {
            file,
            svg: render(panels, 1000, panel_height)?,
        },
        caption,
    ))
}

/// Draws plot `p` of case `spec`: the plot and its caption.
pub fn draw(
    spec: &CaseSpec,
    p: &PlotSpec,
    run: &Run,
    root: &Path,
    refs: &References,
) -> Result<(Plot, String)> {
    match p {
        PlotSpec::Trajectory { speed_points } => {
            let mut markers = Vec::new();
            for (t_id, v_id) in speed_points {
                markers.push((refs.get(t_id)?.value, refs.get(v_id)?.value));
            }
            let mut speed = vec![Series::line("edl", pairs(run, "speed_m_s", 1.0)?)];
            if !markers.is_empty() {
                speed.push(Series::markers("paper (section V text)", markers));
            }
            let forces: Vec<Series> = force_columns(run)
                .iter()
                .map(|c| Ok(Series::line(c, pairs(run, c, 1e-3)?)))
                .collect::<Result<_>>()?;
            let panels = vec![
                Panel {
                    title: format!("{}: altitude", spec.title),
                    x_label: "time [s]".into(),
                    y_label: "altitude [km]".into(),
                    log_y: false,
                    series: vec![Series::line("edl", pairs(run, "altitude_m", 1e-3)?)],
                },
                Panel {
                    title: format!("{}: speed", spec.title),
                    x_label: "time [s]".into(),
                    y_label: "speed [m/s]".into(),
                    log_y: false,
                    series: speed,
                },
                Panel {
                    title: format!("{}: forces", spec.title),
                    x_label: "time [s]".into(),
                    y_label: "force [kN]".into(),
                    log_y: false,
                    series: forces,
                },
            ];
            plot(
                format!("{}_trajectory.svg", spec.id),
                &panels,
                340,
                format!("{}: altitude, speed and forces over time", spec.title),
            )
        }
        PlotSpec::Load {
            stage,
            before_s,
            after_s,
            peak_figure,
        } => {
            let t0 = run
                .summary_number(&format!("stages[{stage}].deploy.time_s"))
                .context("no deployment time")?;
            let t_peak = run.summary_number(&format!("stages[{stage}].peak_force.time_s"));
            let ts = run.time()?;
            let window = |c: &str| -> Result<Vec<(f64, f64)>> {
                let y = run.column(c)?;
                Ok(ts
                    .iter()
                    .zip(y)
                    .filter(|(t, _)| **t >= t0 - before_s && **t <= t0 + after_s)
                    .map(|(t, y)| (*t, y * 1e-3))
                    .collect())
            };
            let mut series: Vec<Series> = force_columns(run)
                .iter()
                .map(|c| Ok(Series::line(c, window(c)?)))
                .collect::<Result<_>>()?;
            if let (Some(id), Some(tp)) = (peak_figure, t_peak) {
                let f = refs.get(id)?;
                series.push(Series::markers(
                    &format!("{} ({})", f.kind.label(), num(f.value)),
                    vec![(tp, f.value)],
                ));
                if let Some(pv) = f.parsim {
                    series.push(Series::markers(
                        &format!("paper ParSim ({})", num(pv)),
                        vec![(tp, pv)],
                    ));
                }
            }
            let panel = Panel {
                title: format!("{}: deployment and inflation load", spec.title),
                x_label: "time [s]".into(),
                y_label: "force [kN]".into(),
                log_y: false,
                series,
            };
            plot(
                format!("{}_load_stage{stage}.svg", spec.id),
                &[panel],
                420,
                format!(
                    "{}: forces around the deployment of stage {stage} ({}){}",
                    spec.title,
                    run.summary_text(&format!("stages[{stage}].name"))
                        .unwrap_or("unnamed"),
                    if peak_figure.is_some() {
                        "; the reference markers are drawn at edl's peak time"
                    } else {
                        ""
                    }
                ),
            )
        }
        PlotSpec::LineTension {
            stage,
            before_s,
            after_s,
            against,
            fine_output_s,
        } => line_tension(
            spec,
            run,
            root,
            (*stage, *before_s, *after_s),
            against.as_deref(),
            *fine_output_s,
        ),
        PlotSpec::Attitude() => {
            let panel = |title: &str, unit: &str, cols: &[(&str, &str)]| -> Result<Panel> {
                Ok(Panel {
                    title: format!("{}: {title}", spec.title),
                    x_label: "time [s]".into(),
                    y_label: unit.into(),
                    log_y: false,
                    series: cols
                        .iter()
                        .map(|(c, label)| Ok(Series::line(label, pairs(run, c, 1.0)?)))
                        .collect::<Result<_>>()?,
                })
            };
            let panels = vec![
                panel(
                    "Euler angles (3-2-1, relative to local NED; like Fig. 19)",
                    "[deg]",
                    &[
                        ("pitch_deg", "pitch θ"),
                        ("yaw_deg", "yaw ψ"),
                        ("roll_deg", "roll φ"),
                    ],
                )?,
                panel(
                    "body rates (like Fig. 20)",
                    "[deg/s]",
                    &[("p_deg_s", "p"), ("q_deg_s", "q"), ("r_deg_s", "r")],
                )?,
                panel(
                    "total angle of attack",
                    "[deg]",
                    &[("alpha_total_deg", "α_t")],
                )?,
            ];
            plot(
                format!("{}_attitude.svg", spec.id),
                &panels,
                340,
                format!(
                    "{}: attitude, body rates and total angle of attack",
                    spec.title
                ),
            )
        }
        PlotSpec::AgainstTumSim { path } => {
            let tum = run_file(Engine::TumSim, &root.join(path), &[])?;
            let panels = vec![
                Panel {
                    title: "Stratos III: speed, ParSim (α = 0) against TumSim (like Fig. 21)"
                        .into(),
                    x_label: "time [s]".into(),
                    y_label: "speed [m/s]".into(),
                    log_y: false,
                    series: vec![
                        Series::line("edl ParSim", pairs(run, "speed_m_s", 1.0)?),
                        Series::line("edl TumSim", pairs(&tum, "speed_m_s", 1.0)?),
                    ],
                },
                Panel {
                    title: "Stratos III: altitude, ParSim (α = 0) against TumSim (like Fig. 22)"
                        .into(),
                    x_label: "time [s]".into(),
                    y_label: "altitude [km]".into(),
                    log_y: false,
                    series: vec![
                        Series::line("edl ParSim", pairs(run, "altitude_m", 1e-3)?),
                        Series::line("edl TumSim", pairs(&tum, "altitude_m", 1e-3)?),
                    ],
                },
            ];
            plot(
                format!("{}_vs_tumsim.svg", spec.id),
                &panels,
                360,
                format!("{}: ParSim against TumSim ({path})", spec.title),
            )
        }
    }
}

/// The (time, kN) samples of `column` in [t0 − before, t0 + after], shifted by `shift` \[s\].
fn window(
    run: &Run,
    column: &str,
    t0: f64,
    before: f64,
    after: f64,
    shift: f64,
) -> Result<Vec<(f64, f64)>> {
    let ts = run.time()?;
    let y = run.column(column)?;
    Ok(ts
        .iter()
        .zip(y)
        .filter(|(t, _)| **t >= t0 - before && **t <= t0 + after)
        .map(|(t, y)| (*t + shift, y * 1e-3))
        .collect())
}

/// The plot [`PlotSpec::LineTension`]: the line tension of `stage` around its line stretch, the
/// snatch and inflation peaks marked, and the stage's load in the case file `against` with its
/// own line stretch moved onto this run's.
fn line_tension(
    spec: &CaseSpec,
    coarse: &Run,
    root: &Path,
    (stage, before, after): (usize, f64, f64),
    against: Option<&str>,
    fine: Option<f64>,
) -> Result<(Plot, String)> {
    let at = |r: &Run, key: &str| {
        r.summary_number(&format!("stages[{stage}].{key}"))
            .with_context(|| format!("no stages[{stage}].{key}"))
    };
    let zoom = |path: &str, r: &Run| -> Result<Option<Run>> {
        let Some(step) = fine else { return Ok(None) };
        let t_ls = at(r, "line_stretch.time_s")?;
        zoomed(&root.join(path), r, t_ls - before, t_ls + after, step).map(Some)
    };
    let fine_run = zoom(&spec.path, coarse)?;
    let run = fine_run.as_ref().unwrap_or(coarse);
    let t_ls = at(run, "line_stretch.time_s")?;
    let name = run
        .summary_text(&format!("stages[{stage}].name"))
        .unwrap_or("unnamed")
        .to_string();
    let mut series = vec![Series::line(
        "line tension (elastic lines)",
        window(run, "line_tension_N", t_ls, before, after, 0.0)?,
    )];
    for (key, label) in [
        ("snatch_force", "snatch (line-stretch) peak"),
        ("inflation_peak_force", "inflation peak"),
    ] {
        if let (Ok(t), Ok(f)) = (
            at(run, &format!("{key}.time_s")),
            at(run, &format!("{key}.force_N")),
        ) {
            series.push(Series::markers(
                &format!("{label} ({} kN)", num(f * 1e-3)),
                vec![(t, f * 1e-3)],
            ));
        }
    }
    let mut caption = format!(
        "{}: line tension of stage {stage} ({name}) from {} s before to {} s after its line \
         stretch (t = {} s)",
        spec.title,
        num(before),
        num(after),
        num(t_ls)
    );
    if let Some(t) = fine_run
        .as_ref()
        .and_then(|_| at(coarse, "line_stretch.time_s").ok())
    {
        caption.push_str(&format!(
            "; rerun over the opening with output every {} s (the full run's line stretch: t = {} s)",
            num(fine.unwrap_or(0.0)),
            num(t)
        ));
    }
    if let Some(path) = against {
        let first = run_file(Engine::ParSim, &root.join(path), &[])?;
        let other = zoom(path, &first)?.unwrap_or(first);
        let t_other = at(&other, "line_stretch.time_s")?;
        let column = format!("force_{name}_N");
        series.push(Series::line(
            &format!("stage load, instantaneous model ({path})"),
            window(&other, &column, t_other, before, after, t_ls - t_other)?,
        ));
        caption.push_str(&format!(
            "; the instantaneous model's load ({path}) drawn with its line stretch (t = {} s) on \
             this run's",
            num(t_other)
        ));
    }
    let panel = Panel {
        title: format!(
            "{}: line tension at the opening of stage {stage}",
            spec.title
        ),
        x_label: "time [s]".into(),
        y_label: "force [kN]".into(),
        log_y: false,
        series,
    };
    plot(
        format!("{}_line_tension_stage{stage}.svg", spec.id),
        &[panel],
        420,
        caption,
    )
}

/// The case `path` rerun over [t_from, t_to] of its run `run` with output every `step` (module
/// documentation).
fn zoomed(path: &Path, run: &Run, t_from: f64, t_to: f64, step: f64) -> Result<Run> {
    let ts = run.time()?;
    let i = ts.partition_point(|t| *t <= t_from).saturating_sub(1);
    let sample = |c: &str| -> Result<f64> {
        run.column(c)?
            .get(i)
            .copied()
            .with_context(|| format!("no sample {i} of `{c}`"))
    };
    let t0 = ts.get(i).copied().context("empty trajectory")?;
    let h_end = interpolate(ts, run.column("altitude_m")?, t_to, Extrapolation::Clamp)
        .context("interpolation")?;
    let number = |v: f64| format!("{v:?}");
    let overrides = vec![
        ("initial.time_s".to_string(), number(t0)),
        (
            "initial.altitude_m".to_string(),
            number(sample("altitude_m")?),
        ),
        ("initial.range_m".to_string(), number(sample("range_m")?)),
        (
            "initial.speed_m_s".to_string(),
            number(sample("speed_m_s")?),
        ),
        (
            "initial.flight_path_angle_deg".to_string(),
            number(sample("flight_path_angle_deg")?),
        ),
        ("ground_altitude_m".to_string(), number(h_end)),
        ("integration.output_step_s".to_string(), number(step)),
        (
            "integration.max_time_s".to_string(),
            number(4.0 * (t_to - t0) + 10.0),
        ),
        ("mass_margin".to_string(), "null".to_string()),
    ];
    run_file(Engine::ParSim, path, &overrides)
}
