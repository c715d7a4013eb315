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
//!   red line (the one-pixel spike of a 190 s axis becomes readable); `ground_track.svg` when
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
use crate::plot::{GroundMark, Lines, Marker, ground_plot, line_plot};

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

/// A time plot of `columns` (those the trajectory has) with the events; None without any.
fn time_plot(
    series: Series<'_>,
    file: &str,
    title: &str,
    y_label: &str,
    columns: &[&str],
    events: &[Marker],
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
        ..Lines::new(title, "time [s]", y_label, &t, &ys)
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
        ),
        time_plot(
            series,
            "speed.svg",
            &format!("{name}: speed"),
            "speed [m/s]",
            &["speed_m_s", "horizontal_speed_m_s", "vertical_speed_m_s"],
            events,
        ),
    ]
}

/// A stage of a ParSim summary as the plots need it.
struct Stage<'a> {
    name: &'a str,
    trigger_s: f64,
    full_open_s: f64,
    limit_n: Option<f64>,
    deploy: Option<(f64, f64)>,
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
        .filter_map(|s| {
            Some(Stage {
                name: s
                    .get("name")
                    .and_then(serde_json::Value::as_str)
                    .unwrap_or("stage"),
                trigger_s: f(s, &["deploy", "time_s"])?,
                full_open_s: f(s, &["full_open", "time_s"])?,
                limit_n: f(s, &["envelope", "max_force", "limit"]),
                deploy: f(s, &["deploy", "east_m"]).zip(f(s, &["deploy", "north_m"])),
            })
        })
        .collect()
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
        ),
    ]
    .into_iter()
    .flatten()
    .collect();
    let Some(t) = series("time_s") else {
        return plots;
    };
    for stage in stages(summary) {
        let column = format!("force_{}_N", stage.name);
        let Some(force) = series(&column) else {
            continue;
        };
        let mut ys = vec![(label(&column).text, force)];
        if let Some(total) = series("total_force_N") {
            ys.push((label("total_force_N").text, total));
        }
        let opening = (stage.full_open_s - stage.trigger_s).max(0.0);
        let window = (
            stage.trigger_s - (0.1 * opening).max(0.2),
            stage.full_open_s + (3.0 * opening).max(1.0),
        );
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
        let title = title(&format!("{} opening", stage.name));
        let lines = Lines {
            events,
            limits: &limits,
            window: Some(window),
            ..Lines::new(&title, "time [s]", "force [N]", &t, &ys)
        };
        plots.push((
            format!("opening_{}.svg", crate::plot::file_stem(stage.name)),
            line_plot(&lines),
        ));
    }
    if let (Some(east), Some(north)) = (series("east_m"), series("north_m")) {
        let mut marks: Vec<GroundMark> = stages(summary)
            .iter()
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
        ),
        time_plot(
            &unwrapped,
            "euler_angles.svg",
            &title("Euler angles (3-2-1, relative to NED; yaw and roll unwrapped)"),
            "angle [deg]",
            &["yaw_deg", "pitch_deg", "roll_deg"],
            events,
        ),
        time_plot(
            series,
            "body_rates.svg",
            &title("body rates"),
            "rate [deg/s]",
            &["p_deg_s", "q_deg_s", "r_deg_s"],
            events,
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
