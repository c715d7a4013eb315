//! SVG plots (plotters, SVG backend): time histories of a single run, and a study's
//! histograms, input–metric scatter plots and the landing-range distribution.
//!
//! Ground plots ([`ground_plot`]): east on x, north on y, in metres from the launch site (the
//! simulator's `east_m`/`north_m`), with equal scales on both axes (one metre is as many
//! pixels east as north, so a circle looks round): the ranges are widened about their centres
//! to the aspect of the plotting area. The launch site (the origin) is always marked. A
//! single run's `ground_track.svg` draws its track with each stage's deployment point (the
//! stage's `deploy.east_m`/`deploy.north_m` in summary.json) and the landing point, labelled;
//! a Monte Carlo's `landing_points.svg` draws the landing point of each completed run (at
//! most [`LANDING_POINTS`], the first in index order) with the nominal run's landing. Both are
//! drawn only when the columns or metrics exist (not for TumSim or 2-D-era outputs).
//!
//! Scatter plots show at most the first [`SCATTER_POINTS`] completed runs (in index order, so
//! the picture does not depend on sharding) against at most [`SCATTER_INPUTS`] inputs, the most
//! influential by |Spearman ρ|, to keep the files small; histograms use all runs,
//! with ⌈2 n^(1/3)⌉ bins (Rice's rule), at most 60.

use std::path::Path;

use plotters::prelude::*;
use rayon::prelude::*;

use crate::error::StudyError;
use crate::output::{Context, write_atomic};
use crate::table::ResultTable;

/// Maximum number of points in a scatter plot.
pub const SCATTER_POINTS: usize = 1500;
/// Maximum number of inputs (panels) in a scatter plot.
pub const SCATTER_INPUTS: usize = 6;
/// Maximum number of landing points in a Monte Carlo's `landing_points.svg`.
pub const LANDING_POINTS: usize = 10_000;

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Line colours (the "tab10" palette: distinct, none too pale on white).
const TAB10: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Inserts an XML comment with the provenance after the `<svg …>` opening tag.
pub fn stamp(svg: String, provenance_line: &str) -> String {
    let comment = format!("<!-- {} -->", provenance_line.replace("--", "- -"));
    match svg
        .find("<svg")
        .and_then(|s| svg[s..].find('>').map(|e| s + e + 1))
    {
        Some(at) => format!("{}\n{comment}{}", &svg[..at], &svg[at..]),
        None => svg,
    }
}

/// The largest magnitude of an axis end: beyond it, plotters' tick search can overflow.
const MAX_AXIS: f64 = 1e300;

/// The padded axis range of the finite `values` (non-finite ones are not drawn), or why there
/// is none that can be drawn: the span or the padded ends are not finite, or lie beyond
/// ±[`MAX_AXIS`]. plotters loops for ever on an infinite range, so every axis goes through here.
fn range_of<'a>(values: impl Iterator<Item = &'a f64>) -> Result<(f64, f64), String> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return Ok((0.0, 1.0));
    }
    let (a, b) = if hi - lo <= 1e-12 * lo.abs().max(1.0) {
        let pad = 0.5 * lo.abs().max(1.0) * 1e-3 + 1e-9;
        (lo - pad, hi + pad)
    } else {
        let pad = 0.03 * (hi - lo);
        (lo - pad, hi + pad)
    };
    let drawable = |x: f64| x.is_finite() && x.abs() <= MAX_AXIS;
    if drawable(a) && drawable(b) && (b - a).is_finite() && b > a {
        Ok((a, b))
    } else {
        Err(format!(
            "the values span {} to {}: no finite axis range holds them",
            edl_core::limits::format_number(lo),
            edl_core::limits::format_number(hi)
        ))
    }
}

/// A time-history plot: one or more series against a common x. Returns the SVG text.
pub fn line_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<String, String> {
    let mut svg = String::new();
    let result: PlotResult = (|| {
        let root = SVGBackend::with_string(&mut svg, (900, 540)).into_drawing_area();
        root.fill(&WHITE)?;
        let (x0, x1) = range_of(x.iter())?;
        let (y0, y1) = range_of(series.iter().flat_map(|(_, v)| v.iter()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()?;
        // A `total…` series goes underneath, wider and pale, so the parts stay visible.
        let mut order: Vec<usize> = (0..series.len()).collect();
        order.sort_by_key(|&k| !series[k].0.starts_with("total"));
        for k in order {
            let (name, y) = &series[k];
            let (color, width) = if name.starts_with("total") {
                (RGBColor(120, 120, 120).mix(0.5), 4)
            } else {
                (TAB10[k % TAB10.len()].to_rgba(), 2)
            };
            chart
                .draw_series(LineSeries::new(
                    x.iter()
                        .zip(y)
                        .filter(|(a, b)| a.is_finite() && b.is_finite())
                        .map(|(&a, &b)| (a, b)),
                    color.stroke_width(width),
                ))?
                .label(name.clone())
                .legend(move |(px, py)| {
                    PathElement::new(vec![(px, py), (px + 20, py)], color.stroke_width(width))
                });
        }
        if series.len() > 1 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    })();
    result.map_err(|e| e.to_string())?;
    Ok(svg)
}

/// A histogram of `values` with optional vertical markers (label, x).
pub fn histogram(
    title: &str,
    x_label: &str,
    values: &[f64],
    markers: &[(String, f64)],
) -> Result<String, String> {
    let mut svg = String::new();
    let n = values.len().max(1);
    let bins = ((2.0 * (n as f64).cbrt()).ceil() as usize).clamp(1, 60);
    let (lo, hi) = range_of(values.iter())?;
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for &v in values {
        let b = (((v - lo) / width).floor().max(0.0) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.08;
    let result: PlotResult = (|| {
        let root = SVGBackend::with_string(&mut svg, (900, 540)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(lo..hi, 0.0..top)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("runs")
            .draw()?;
        chart.draw_series(counts.iter().enumerate().map(|(b, &c)| {
            let x0 = lo + b as f64 * width;
            Rectangle::new([(x0, 0.0), (x0 + width, c as f64)], BLUE.mix(0.55).filled())
        }))?;
        for (k, (label, x)) in markers.iter().enumerate() {
            let color = TAB10[(k + 1) % TAB10.len()].to_rgba();
            chart
                .draw_series(LineSeries::new(
                    vec![(*x, 0.0), (*x, top)],
                    color.stroke_width(2),
                ))?
                .label(label.clone())
                .legend(move |(px, py)| {
                    PathElement::new(vec![(px, py), (px + 20, py)], color.stroke_width(2))
                });
        }
        if !markers.is_empty() {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    })();
    result.map_err(|e| e.to_string())?;
    Ok(svg)
}

/// Scatter plots of one metric against each input, in a grid of panels.
pub fn scatter_panels(
    metric: &str,
    inputs: &[(String, Vec<f64>)],
    y: &[f64],
) -> Result<String, String> {
    let mut svg = String::new();
    let panels = inputs.len().max(1);
    let cols = panels.min(3);
    let rows = panels.div_ceil(cols);
    let result: PlotResult = (|| {
        let root = SVGBackend::with_string(&mut svg, (400 * cols as u32, 320 * rows as u32 + 40))
            .into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(&format!("{metric} against the inputs"), ("sans-serif", 22))?;
        let (y0, y1) = range_of(y.iter())?;
        for (area, (name, x)) in root.split_evenly((rows, cols)).into_iter().zip(inputs) {
            let (x0, x1) = range_of(x.iter())?;
            let mut chart = ChartBuilder::on(&area)
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            chart
                .configure_mesh()
                .x_desc(name.as_str())
                .x_labels(5)
                .y_labels(5)
                .draw()?;
            chart.draw_series(
                x.iter()
                    .zip(y)
                    .map(|(&a, &b)| Circle::new((a, b), 2, BLUE.mix(0.4).filled())),
            )?;
        }
        root.present()?;
        Ok(())
    })();
    result.map_err(|e| e.to_string())?;
    Ok(svg)
}

/// Axis ranges holding `x` and `y` (each widened about its centre) whose spans are in the
/// ratio of the plotting area's pixels `(w, h)`: equal scales on both axes.
pub fn equal_scale(
    x: (f64, f64),
    y: (f64, f64),
    (w, h): (u32, u32),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let scale = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let (xc, yc) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
    let (hx, hy) = (0.5 * scale * w, 0.5 * scale * h);
    ((xc - hx)..(xc + hx), (yc - hy)..(yc + hy))
}

/// A labelled point of a ground plot: (label, east \[m\], north \[m\]).
pub type GroundMark = (String, f64, f64);

/// A plan view, east \[m\] on x against north \[m\] on y at equal scales (module docs): an
/// optional track (a line through the finite (east, north) pairs), a cloud of points, the
/// launch site at the origin and labelled marks. Returns the SVG text.
pub fn ground_plot(
    title: &str,
    track: Option<(&[f64], &[f64])>,
    points: &[(f64, f64)],
    marks: &[GroundMark],
) -> Result<String, String> {
    let finite = |&(e, n): &(f64, f64)| e.is_finite() && n.is_finite();
    let track_points: Vec<(f64, f64)> = track
        .map(|(e, n)| {
            e.iter()
                .copied()
                .zip(n.iter().copied())
                .filter(finite)
                .collect()
        })
        .unwrap_or_default();
    let cloud: Vec<(f64, f64)> = points.iter().copied().filter(finite).collect();
    let marks: Vec<&GroundMark> = marks
        .iter()
        .filter(|(_, e, n)| e.is_finite() && n.is_finite())
        .collect();
    let all = || {
        track_points
            .iter()
            .chain(&cloud)
            .copied()
            .chain(marks.iter().map(|(_, e, n)| (*e, *n)))
            .chain(std::iter::once((0.0, 0.0)))
    };
    let east: Vec<f64> = all().map(|p| p.0).collect();
    let north: Vec<f64> = all().map(|p| p.1).collect();
    let (e0, e1) = range_of(east.iter())?;
    let (n0, n1) = range_of(north.iter())?;
    let mut svg = String::new();
    let result: PlotResult = (|| {
        let root = SVGBackend::with_string(&mut svg, (820, 760)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 22))?;
        let build = |x: std::ops::Range<f64>, y: std::ops::Range<f64>| {
            ChartBuilder::on(&root)
                .margin(14)
                .x_label_area_size(45)
                .y_label_area_size(80)
                .build_cartesian_2d(x, y)
        };
        // The plotting area's pixels: widen the shorter span so that both scales agree.
        let (w, h) = build(0.0..1.0, 0.0..1.0)?.plotting_area().dim_in_pixel();
        let (x, y) = equal_scale((e0, e1), (n0, n1), (w, h));
        if ![x.start, x.end, y.start, y.end]
            .iter()
            .all(|v| v.is_finite() && v.abs() <= MAX_AXIS)
        {
            return Err("the ground plot's equal-scale axes are not finite".into());
        }
        let mut chart = build(x, y)?;
        chart
            .configure_mesh()
            .x_desc("east of the launch site [m]")
            .y_desc("north of the launch site [m]")
            .draw()?;
        if !cloud.is_empty() {
            let color = BLUE.mix(0.35);
            chart
                .draw_series(cloud.iter().map(|&p| Circle::new(p, 2, color.filled())))?
                .label(format!("landing points ({})", cloud.len()))
                .legend(move |(px, py)| Circle::new((px + 10, py), 3, color.filled()));
        }
        if !track_points.is_empty() {
            let color = TAB10[0];
            chart
                .draw_series(LineSeries::new(
                    track_points.iter().copied(),
                    color.stroke_width(2),
                ))?
                .label("ground track")
                .legend(move |(px, py)| {
                    PathElement::new(vec![(px, py), (px + 20, py)], color.stroke_width(2))
                });
        }
        let site = RGBColor(0, 0, 0);
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                8,
                site.filled(),
            )))?
            .label("launch site")
            .legend(move |(px, py)| TriangleMarker::new((px + 10, py), 6, site.filled()));
        for (k, (label, e, n)) in marks.iter().enumerate() {
            let color = TAB10[(k + 1) % TAB10.len()];
            chart.draw_series(std::iter::once(
                EmptyElement::at((*e, *n))
                    + Cross::new((0, 0), 7, color.stroke_width(3))
                    + Text::new(label.clone(), (9, -14), ("sans-serif", 15)),
            ))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    })();
    result.map_err(|e| e.to_string())?;
    Ok(svg)
}

/// File-name form of a metric name.
pub fn file_stem(metric: &str) -> String {
    metric
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect::<String>()
        .trim_matches('_')
        .to_string()
}

/// Written plot names, and notes on the plots left out.
#[derive(Debug, Default)]
struct Written {
    names: Vec<String>,
    notes: Vec<String>,
}

impl Written {
    /// Writes the SVG, or notes why there is none (a plot that cannot be drawn is left out of
    /// the report with its reason; it does not fail the study).
    fn save(
        &mut self,
        dir: &Path,
        name: String,
        svg: Result<String, String>,
        line: &str,
    ) -> Result<(), StudyError> {
        match svg {
            Ok(svg) => {
                write_atomic(&dir.join(&name), stamp(svg, line).as_bytes())?;
                self.names.push(name);
            }
            Err(reason) => self.notes.push(format!("plot {name} left out: {reason}")),
        }
        Ok(())
    }
}

/// Writes the study plots; returns the file names written and notes on those left out.
pub fn write_plots(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
    key: &[usize],
    analysis: &crate::output::Analysis,
) -> Result<(Vec<String>, Vec<String>), StudyError> {
    let line = ctx.provenance.line();
    let ok: Vec<&crate::table::Row> = table.rows.iter().filter(|r| r.is_ok()).collect();
    let per_metric: Vec<Result<Written, StudyError>> = key
        .par_iter()
        .map(|&k| {
            let mut written = Written::default();
            let values = table.metric_values(k);
            if values.is_empty() {
                return Ok(written);
            }
            let metric = &table.metrics[k];
            written.save(
                dir,
                format!("hist_{}.svg", file_stem(metric)),
                histogram(&format!("Distribution of {metric}"), metric, &values, &[]),
                &line,
            )?;
            let pts: Vec<&&crate::table::Row> = ok
                .iter()
                .filter(|r| r.values[k].is_some())
                .take(SCATTER_POINTS)
                .collect();
            let y: Vec<f64> = pts.iter().filter_map(|r| r.values[k]).collect();
            let mut order: Vec<(usize, f64)> = analysis
                .sensitivity
                .iter()
                .filter(|e| e.0 == k)
                .map(|e| (e.1, e.3.abs()))
                .collect();
            order.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            let mut chosen: Vec<usize> = order.iter().map(|e| e.0).take(SCATTER_INPUTS).collect();
            if chosen.is_empty() {
                // String parameters (a Choice of strings) have no axis: never a panel.
                chosen = (0..table.parameters.len())
                    .filter(|&j| !table.is_text(j))
                    .take(SCATTER_INPUTS)
                    .collect();
            }
            if chosen.is_empty() {
                return Ok(written);
            }
            let inputs: Vec<(String, Vec<f64>)> = chosen
                .iter()
                .map(|&j| {
                    (
                        table.parameters[j].clone(),
                        pts.iter().map(|r| r.inputs[j]).collect(),
                    )
                })
                .collect();
            written.save(
                dir,
                format!("scatter_{}.svg", file_stem(metric)),
                scatter_panels(metric, &inputs, &y),
                &line,
            )?;
            Ok(written)
        })
        .collect();
    let mut all = Written::default();
    for r in per_metric {
        let w = r?;
        all.names.extend(w.names);
        all.notes.extend(w.notes);
    }
    if let (Some(ke), Some(kn)) = (
        table.metric_index("landing.east_m"),
        table.metric_index("landing.north_m"),
    ) {
        let points: Vec<(f64, f64)> = ok
            .iter()
            .filter_map(|r| Some((r.values[ke]?, r.values[kn]?)))
            .take(LANDING_POINTS)
            .collect();
        if !points.is_empty() {
            let nominal = match (table.nominal.values[ke], table.nominal.values[kn]) {
                (Some(e), Some(n)) if table.nominal.is_ok() => {
                    vec![("nominal landing".to_string(), e, n)]
                }
                _ => Vec::new(),
            };
            all.save(
                dir,
                "landing_points.svg".to_string(),
                ground_plot("Landing points", None, &points, &nominal),
                &line,
            )?;
        }
    }
    if let Some(k) = table.metric_index("landing.range_m") {
        let values = table.metric_values(k);
        if !values.is_empty() {
            let mut sorted = values.clone();
            sorted.sort_by(f64::total_cmp);
            let markers: Vec<(String, f64)> =
                [("p5", 0.05), ("p50", 0.5), ("p95", 0.95), ("p99", 0.99)]
                    .iter()
                    .map(|(l, p)| {
                        let x = crate::stats::percentile_sorted(&sorted, *p);
                        (format!("{l} = {x:.0} m"), x)
                    })
                    .collect();
            all.save(
                dir,
                "landing_range.svg".to_string(),
                histogram("Landing range", "landing range [m]", &values, &markers),
                &line,
            )?;
        }
    }
    Ok((all.names, all.notes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinite_ranges_are_refused_not_drawn() {
        // plotters loops for ever on an infinite axis range: such plots must be refused.
        assert!(range_of([-1.7e308, 1.7e308].iter()).is_err());
        assert!(histogram("h", "x", &[-1.7e308, 1.7e308], &[]).is_err());
        assert!(
            line_plot(
                "t",
                "x",
                "y",
                &[0.0, 1.0],
                &[("y".into(), vec![0.0, 1e308])]
            )
            .is_err()
        );
        // Non-finite values are skipped; finite ranges still draw.
        assert_eq!(
            range_of([f64::NAN, 1.0, 1.0].iter())
                .ok()
                .map(|r| r.0 < 1.0),
            Some(true)
        );
        let svg = histogram("h", "x", &[1.0, 2.0, 3.0], &[]).unwrap_or_default();
        assert!(svg.contains("<svg"));
    }

    #[test]
    fn ground_plots_have_equal_scales_and_their_marks() {
        // A span of 100 m east and 10 m north on 700 × 500 pixels: north widened to 500/700 of
        // the east span (71.43 m) about its centre; both hold their data.
        let (x, y) = equal_scale((0.0, 100.0), (-5.0, 5.0), (700, 500));
        assert_eq!((x.start, x.end), (0.0, 100.0));
        assert!((y.end - y.start - 100.0 * 500.0 / 700.0).abs() < 1e-9);
        assert!((y.start + y.end).abs() < 1e-12);
        assert!(((x.end - x.start) / 700.0 - (y.end - y.start) / 500.0).abs() < 1e-12);
        // A track around a circle of 1 km (NaN samples skipped), a deployment and a landing.
        let (e, n): (Vec<f64>, Vec<f64>) = (0..=64)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::TAU / 64.0;
                (1000.0 * a.sin(), 1000.0 * (1.0 - a.cos()))
            })
            .chain(std::iter::once((f64::NAN, 1.0)))
            .unzip();
        let marks = vec![
            ("drogue deploys".to_string(), 0.0, 0.0),
            ("landing".to_string(), 10.0, 5.0),
            ("dropped".to_string(), f64::NAN, 0.0),
        ];
        let svg = ground_plot("Ground track", Some((&e, &n)), &[], &marks).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for label in ["drogue deploys", "landing", "launch site", "ground track"] {
            assert!(svg.contains(label), "{label}");
        }
        assert!(!svg.contains("NaN") && !svg.contains("dropped"));
        let cloud = ground_plot("Landing points", None, &[(1.0, 2.0), (3.0, -1.0)], &[]).unwrap();
        assert!(cloud.contains("landing points (2)"));
    }
}
