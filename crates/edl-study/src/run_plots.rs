//! The plots of a single run, each titled with the case's name, labelled with
//! [`crate::labels`], and (time plots) marked with the run's events as dashed vertical lines
//! (release, each stage's trigger, line stretch, full opening, disreef, release of a stage,
//! landing; TumSim: report altitudes and the end of the run):
//!
//! - ParSim: `altitude.svg`, `speed.svg` (total, horizontal, vertical), `forces.svg` (body
//!   drag, each stage's force and the total, like the paper's Figs. 11–13); per deployed stage
//!   `opening_<stage>.svg`: its force and the total zoomed on its opening (from a tenth of
//!   the opening's duration before its trigger to three times the duration from trigger to
//!   full opening after it, at least 1 s), with the stage's `max_force` envelope limit as a
//!   red line (the one-pixel spike of a 190 s axis becomes readable); per stage that reached
//!   line stretch `line_stretch_<stage>.svg`: its load `force_<stage>_N` (on elastic lines the
//!   line tension) from 1 s before its line stretch to 1 s after it (clipped to the
//!   trajectory), the line stretch marked as an event, the `max_force` limit as a red line
//!   (labelled with its value) when the case has one, and the located peaks as circles in the
//!   legend with their force and time: on elastic lines the snatch and the inflation peak
//!   (`snatch_force`, `inflation_peak_force`), otherwise the stage's `peak_force`.
//!   **Resolution**: the line joins the trajectory's rows, every `output_step_s` plus a row at
//!   each event (0.1 s in the examples: about 20 rows in the 2 s window, the x-axis label says
//!   how many and the largest gap), which does not resolve a snatch of a few hundredths of a
//!   second: the line may pass far below a peak. The circles are the peaks the simulator
//!   located between the rows (their values and times are those of summary.json), so the plot
//!   never hides one; a peak outside the window is not drawn. `ground_track.svg` when
//!   the trajectory has `east_m`/`north_m` (a 3-D run): the track from the launch site at
//!   equal scales with each stage's deployment point and the landing point, labelled.
//! - TumSim: `altitude.svg`, `speed.svg`, `attitude.svg`: the total angle of attack and the
//!   angle between the parachute bay's normal (`bay_normal_body`, default the base, −x, where
//!   it equals α_total) and the flow, TumSim's column `bay_flow_angle_deg`;
//!   `euler_angles.svg`: the 3-2-1 angles
//!   relative to NED, yaw and roll unwrapped (a jump of more than 180° between samples is
//!   taken as a wrap and removed by whole turns, so that a wrap is not drawn as a tumble);
//!   `body_rates.svg` (Figs. 17–20).

use crate::labels::{label, with_unit};
use crate::plot::{GroundMark, Lines, Located, Marker, ground_plot, line_plot};

/// A named plot: the file name and its SVG text, or why it cannot be drawn.
pub type NamedPlot = (String, Result<String, String>);

/// A trajectory column by name.
pub type Series<'a> = &'a dyn Fn(&str) -> Option<Vec<f64>>;

/// How an event reads on a plot (`trigger`, `drogue` → "drogue deploys").
pub fn event_label(kind: &str, stage: &str) -> String {
    let what = match kind {
        "trigger" => "deploys",
        "line_stretch" => "line stretch",
        "full_open" => "full open",
        "overinflation_end" => "overinflation ends",
        "disreef" => "disreefs",
        "released" => "released",
        "ground_impact" => "landing",
        other => other,
    };
    let what = what.replace('_', " ");
    if stage.is_empty() {
        what
    } else {
        format!("{stage} {what}")
    }
}

/// What a zoomed time plot adds to its series (the default: nothing, all of the run, x-axis
/// label `time [s]`).
#[derive(Debug, Clone, Copy, Default)]
struct Zoom<'a> {
    /// The x window (None: all of the run).
    window: Option<(f64, f64)>,
    /// Horizontal limit lines: (legend label, y).
    limits: &'a [Marker],
    /// Located points: (legend label, x, y).
    points: &'a [Located],
    /// The x-axis label (None: `time [s]`).
    x_label: Option<&'a str>,
}

/// A time plot of `columns` (those the trajectory has) with the events, zoomed by `zoom`;
/// None without any of the columns.
fn time_plot(
    series: Series<'_>,
    file: &str,
    title: &str,
    y_label: &str,
    columns: &[&str],
    events: &[Marker],
    zoom: Zoom<'_>,
) -> Option<NamedPlot> {
    let t = series("time_s")?;
    let ys: Vec<(String, Vec<f64>)> = columns
        .iter()
        .filter_map(|c| series(c).map(|v| (label(c).text, v)))
        .collect();
    if ys.is_empty() {
        return None;
    }
    let lines = Lines {
        events,
        limits: zoom.limits,
        points: zoom.points,
        window: zoom.window,
        ..Lines::new(title, zoom.x_label.unwrap_or("time [s]"), y_label, &t, &ys)
    };
    Some((file.to_string(), line_plot(&lines)))
}

/// `values` unwrapped: a step of more than 180° is taken as a wrap and removed by whole turns.
pub fn unwrap_degrees(values: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(values.len());
    let mut turns = 0.0;
    let mut last: Option<f64> = None;
    for &v in values {
        if let (Some(l), true) = (last, v.is_finite()) {
            let step = v - l;
            if step.abs() > 180.0 {
                turns -= 360.0 * (step / 360.0).round();
            }
        }
        if v.is_finite() {
            last = Some(v);
        }
        out.push(v + turns);
    }
    out
}

/// `altitude.svg` and `speed.svg` (total, horizontal and vertical speed where the trajectory
/// has them) of either simulator.
fn altitude_and_speed(series: Series<'_>, name: &str, events: &[Marker]) -> [Option<NamedPlot>; 2] {
    [
        time_plot(
            series,
            "altitude.svg",
            &format!("{name}: altitude"),
            "altitude [m]",
            &["altitude_m"],
            events,
            Zoom::default(),
        ),
        time_plot(
            series,
            "speed.svg",
            &format!("{name}: speed"),
            "speed [m/s]",
            &["speed_m_s", "horizontal_speed_m_s", "vertical_speed_m_s"],
            events,
            Zoom::default(),
        ),
    ]
}

/// A stage of a ParSim summary as the plots need it.
struct Stage<'a> {
    name: &'a str,
    /// Trigger and full opening \[s\] (None: the stage never opened fully).
    opening: Option<(f64, f64)>,
    /// Line stretch \[s\] (None: never reached).
    line_stretch_s: Option<f64>,
    limit_n: Option<f64>,
    deploy: Option<(f64, f64)>,
    /// The located peaks (what, force \[N\], time \[s\]): on elastic lines the snatch and the
    /// inflation peak (those the summary has), otherwise the stage's peak.
    peaks: Vec<(&'static str, f64, f64)>,
}

fn stages(summary: &serde_json::Value) -> Vec<Stage<'_>> {
    let f = |v: &serde_json::Value, path: &[&str]| {
        path.iter()
            .try_fold(v, |v, k| v.get(k))
            .and_then(serde_json::Value::as_f64)
    };
    summary
        .get("stages")
        .and_then(serde_json::Value::as_array)
        .into_iter()
        .flatten()
        .map(|s| {
            let peak = |key: &str, what: &'static str| {
                Some((what, f(s, &[key, "force_N"])?, f(s, &[key, "time_s"])?))
            };
            let mut peaks: Vec<_> = [
                peak("snatch_force", "snatch"),
                peak("inflation_peak_force", "inflation peak"),
            ]
            .into_iter()
            .flatten()
            .collect();
            if peaks.is_empty() {
                peaks.extend(peak("peak_force", "peak"));
            }
            Stage {
                name: s
                    .get("name")
                    .and_then(serde_json::Value::as_str)
                    .unwrap_or("stage"),
                opening: f(s, &["deploy", "time_s"]).zip(f(s, &["full_open", "time_s"])),
                line_stretch_s: f(s, &["line_stretch", "time_s"]),
                limit_n: f(s, &["envelope", "max_force", "limit"]),
                deploy: f(s, &["deploy", "east_m"]).zip(f(s, &["deploy", "north_m"])),
                peaks,
            }
        })
        .collect()
}

/// Half the window of a `line_stretch_<stage>.svg` plot \[s\].
pub const LINE_STRETCH_HALF_WINDOW_S: f64 = 1.0;

/// The window of a `line_stretch_<stage>.svg` plot: line stretch ± [`LINE_STRETCH_HALF_WINDOW_S`],
/// clipped to the trajectory's times `t` (None without any).
pub fn line_stretch_window(line_stretch_s: f64, t: &[f64]) -> Option<(f64, f64)> {
    let (first, last) = (t.first()?, t.last()?);
    Some((
        (line_stretch_s - LINE_STRETCH_HALF_WINDOW_S).max(*first),
        (line_stretch_s + LINE_STRETCH_HALF_WINDOW_S).min(*last),
    ))
}

/// The x-axis label of a line-stretch plot: the resolution of the trajectory in `window` (how
/// many rows, the largest gap between two of them).
fn resolution_label(t: &[f64], (a, b): (f64, f64)) -> String {
    let inside: Vec<f64> = t.iter().copied().filter(|x| *x >= a && *x <= b).collect();
    let gap = inside.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    // to the millisecond: the rows are `output_step_s` apart or closer (events)
    let gap = (gap * 1e3).round() / 1e3;
    format!(
        "time [s]: {} trajectory rows in the window, at most {gap} s apart; circles: the located peaks",
        inside.len()
    )
}

/// The plots of a ParSim run (module docs). `events`: (label, time) of the run's events.
pub fn parsim_plots(
    name: &str,
    series: Series<'_>,
    force_columns: &[&str],
    events: &[Marker],
    summary: &serde_json::Value,
) -> Vec<NamedPlot> {
    let title = |what: &str| format!("{name}: {what}");
    let [altitude, speed] = altitude_and_speed(series, name, events);
    let mut plots: Vec<NamedPlot> = [
        altitude,
        speed,
        time_plot(
            series,
            "forces.svg",
            &title("forces"),
            "force [N]",
            force_columns,
            events,
            Zoom::default(),
        ),
    ]
    .into_iter()
    .flatten()
    .collect();
    let Some(t) = series("time_s") else {
        return plots;
    };
    let stages = stages(summary);
    for stage in &stages {
        let column = format!("force_{}_N", stage.name);
        if series(&column).is_none() {
            continue;
        }
        let stem = crate::plot::file_stem(stage.name);
        let limits: Vec<Marker> = stage
            .limit_n
            .map(|x| {
                (
                    format!("{} force limit {} N", stage.name, crate::output::fmt_sig(x)),
                    x,
                )
            })
            .into_iter()
            .collect();
        if let Some((trigger_s, full_open_s)) = stage.opening {
            let opening = (full_open_s - trigger_s).max(0.0);
            let window = (
                trigger_s - (0.1 * opening).max(0.2),
                full_open_s + (3.0 * opening).max(1.0),
            );
            plots.extend(time_plot(
                series,
                &format!("opening_{stem}.svg"),
                &title(&format!("{} opening", stage.name)),
                "force [N]",
                &[&column, "total_force_N"],
                events,
                Zoom {
                    window: Some(window),
                    limits: &limits,
                    ..Zoom::default()
                },
            ));
        }
        let Some(window) = stage
            .line_stretch_s
            .and_then(|ls| line_stretch_window(ls, &t))
        else {
            continue;
        };
        let points: Vec<Located> = stage
            .peaks
            .iter()
            .map(|(what, force, time)| {
                (
                    format!(
                        "{} {what} {} N at {} s",
                        stage.name,
                        crate::output::fmt_sig(*force),
                        crate::output::fmt_sig(*time)
                    ),
                    *time,
                    *force,
                )
            })
            .collect();
        let x_label = resolution_label(&t, window);
        plots.extend(time_plot(
            series,
            &format!("line_stretch_{stem}.svg"),
            &title(&format!("{} load at line stretch ± 1 s", stage.name)),
            "force [N]",
            &[&column],
            events,
            Zoom {
                window: Some(window),
                limits: &limits,
                points: &points,
                x_label: Some(&x_label),
            },
        ));
    }
    if let (Some(east), Some(north)) = (series("east_m"), series("north_m")) {
        let mut marks: Vec<GroundMark> = stages
            .iter()
            .filter(|s| s.opening.is_some())
            .filter_map(|s| s.deploy.map(|(e, n)| (format!("{} deploys", s.name), e, n)))
            .collect();
        let point =
            |v: &serde_json::Value| Some((v.get("east_m")?.as_f64()?, v.get("north_m")?.as_f64()?));
        if let Some((e, n)) = summary.get("landing").and_then(point) {
            marks.push(("landing".to_string(), e, n));
        }
        plots.push((
            "ground_track.svg".to_string(),
            ground_plot(&title("ground track"), Some((&east, &north)), &[], &marks),
        ));
    }
    plots
}

/// The plots of a TumSim run (module docs).
pub fn tumsim_plots(name: &str, series: Series<'_>, events: &[Marker]) -> Vec<NamedPlot> {
    let title = |what: &str| format!("{name}: {what}");
    let unwrapped = |c: &str| {
        let v = series(c)?;
        Some(if c == "pitch_deg" {
            v
        } else {
            unwrap_degrees(&v)
        })
    };
    let alpha = with_unit("alpha_total_deg");
    let [altitude, speed] = altitude_and_speed(series, name, events);
    [
        altitude,
        speed,
        time_plot(
            series,
            "attitude.svg",
            &title("total angle of attack and bay normal (bay_normal_body) to flow angle"),
            &alpha,
            &["alpha_total_deg", "bay_flow_angle_deg"],
            events,
            Zoom::default(),
        ),
        time_plot(
            &unwrapped,
            "euler_angles.svg",
            &title("Euler angles (3-2-1, relative to NED; yaw and roll unwrapped)"),
            "angle [deg]",
            &["yaw_deg", "pitch_deg", "roll_deg"],
            events,
            Zoom::default(),
        ),
        time_plot(
            series,
            "body_rates.svg",
            &title("body rates"),
            "rate [deg/s]",
            &["p_deg_s", "q_deg_s", "r_deg_s"],
            events,
            Zoom::default(),
        ),
    ]
    .into_iter()
    .flatten()
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_stretch_plots_only_for_stages_that_reached_it() {
        let t: Vec<f64> = (0..=100).map(|k| f64::from(k) / 10.0).collect();
        let force: Vec<f64> = t
            .iter()
            .map(|x| if *x > 5.0 { 100.0 } else { 0.0 })
            .collect();
        let series = |c: &str| match c {
            "time_s" => Some(t.clone()),
            "force_drogue_N" | "force_main_N" | "force_late_N" => Some(force.clone()),
            _ => None,
        };
        let summary = serde_json::json!({"stages": [
            {"name": "drogue", "line_stretch": {"time_s": 5.0},
             "deploy": {"time_s": 4.9}, "full_open": {"time_s": 5.2},
             "peak_force": {"force_N": 500.0, "time_s": 5.2},
             "snatch_force": {"force_N": 900.0, "time_s": 5.004},
             "inflation_peak_force": {"force_N": 700.0, "time_s": 5.15},
             "envelope": {"max_force": {"limit": 1000.0}}},
            {"name": "main", "line_stretch": null, "deploy": {"time_s": 9.9}},
            {"name": "late", "line_stretch": {"time_s": 9.5},
             "peak_force": {"force_N": 100.0, "time_s": 9.6}, "envelope": {}},
        ]});
        let plots = parsim_plots("T", &series, &[], &[], &summary);
        let names: Vec<&str> = plots.iter().map(|p| p.0.as_str()).collect();
        // (no altitude, speed or forces columns: none of those plots)
        assert_eq!(
            names,
            [
                "opening_drogue.svg",
                "line_stretch_drogue.svg",
                "line_stretch_late.svg"
            ]
        );
        let drogue = plots[1].1.clone().unwrap_or_default();
        for label in [
            "drogue force limit 1000.00 N",
            "drogue snatch 900.000 N at 5.00400 s",
            "drogue inflation peak 700.000 N at 5.15000 s",
            "21 trajectory rows in the window, at most 0.1 s apart",
        ] {
            assert!(drogue.contains(label), "{label}");
        }
        // elastic lines: the snatch and inflation peaks, not the stage's peak
        assert!(!drogue.contains("drogue peak"));
        let late = plots[2].1.clone().unwrap_or_default();
        assert!(late.contains("late peak 100.000 N at 9.60000 s") && !late.contains("limit"));
        assert_eq!(line_stretch_window(5.0, &t), Some((4.0, 6.0)));
        assert_eq!(line_stretch_window(9.5, &t), Some((8.5, 10.0)));
        assert_eq!(line_stretch_window(0.5, &t), Some((0.0, 1.5)));
        assert_eq!(line_stretch_window(0.5, &[]), None);
    }

    #[test]
    fn unwrapping_removes_whole_turns_only() {
        let v = [170.0, 179.0, -179.0, -170.0, 10.0, f64::NAN, 20.0];
        let u = unwrap_degrees(&v);
        assert_eq!(&u[..5], &[170.0, 179.0, 181.0, 190.0, 370.0]);
        assert!(u[5].is_nan());
        assert_eq!(u[6], 380.0);
        assert_eq!(event_label("trigger", "drogue"), "drogue deploys");
        assert_eq!(event_label("ground_impact", ""), "landing");
        assert_eq!(event_label("altitude_1000_m", ""), "altitude 1000 m");
    }
}
