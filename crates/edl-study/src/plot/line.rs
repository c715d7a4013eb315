//! Time histories: one or more series against a common x (time), with the run's events as
//! labelled vertical dashed lines (deployment, line stretch, full opening, disreef, hand-off,
//! landing; events at the same time share one label), limits as red horizontal lines in the legend (a stage's force limit) and located
//! points as filled circles with a black rim, each in the legend (a peak found between the
//! samples, which a line through the samples would cut off). A `total…` series goes
//! underneath, wider and pale, so that its parts stay visible. With an x window only the
//! samples, limits and points inside it set the y range (a zoom on one opening); events and
//! points outside it are not drawn.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{LIMIT, Marker, TAB10, TITLE_SIZE, draw_legend, range_of, render_svg};

/// A located point of a line plot: (legend label, x, y).
pub type Located = (String, f64, f64);

/// Radius of a located point's circle [px].
const POINT_RADIUS: i32 = 5;

/// What a line plot shows.
#[derive(Debug, Clone, Copy)]
pub struct Lines<'a> {
    /// Title (with the case's name).
    pub title: &'a str,
    /// x-axis label with unit.
    pub x_label: &'a str,
    /// y-axis label with unit.
    pub y_label: &'a str,
    /// The common x values.
    pub x: &'a [f64],
    /// (legend label, y values) per series.
    pub series: &'a [(String, Vec<f64>)],
    /// Events: (label, x) drawn as vertical dashed lines with the label beside them.
    pub events: &'a [Marker],
    /// Limits: (legend label, y) drawn as horizontal red lines.
    pub limits: &'a [Marker],
    /// Located points: (legend label, x, y) drawn as filled circles.
    pub points: &'a [Located],
    /// The x window to show (None: all of x).
    pub window: Option<(f64, f64)>,
}

impl<'a> Lines<'a> {
    /// Series against x, without events, limits or window.
    pub fn new(
        title: &'a str,
        x_label: &'a str,
        y_label: &'a str,
        x: &'a [f64],
        series: &'a [(String, Vec<f64>)],
    ) -> Self {
        Lines {
            title,
            x_label,
            y_label,
            x,
            series,
            events: &[],
            limits: &[],
            points: &[],
            window: None,
        }
    }
}

/// Draws a line plot; returns the SVG text, or why it cannot be drawn.
pub fn line_plot(p: &Lines<'_>) -> Result<String, String> {
    let inside = |t: f64| p.window.is_none_or(|(a, b)| t >= a && t <= b);
    render_svg((900, 540), |root, _| {
        let (x0, x1) = match p.window {
            Some((a, b)) if b > a => (a, b),
            _ => range_of(p.x.iter())?,
        };
        let visible = p.series.iter().flat_map(|(_, v)| {
            v.iter()
                .zip(p.x)
                .filter(|&(_, &t)| inside(t))
                .map(|(y, _)| y)
        });
        let points: Vec<&Located> = p
            .points
            .iter()
            .filter(|(_, x, y)| x.is_finite() && y.is_finite() && *x >= x0 && *x <= x1)
            .collect();
        let (y0, y1) = range_of(
            visible
                .chain(p.limits.iter().map(|(_, y)| y))
                .chain(points.iter().map(|(_, _, y)| y)),
        )?;
        let mut chart = ChartBuilder::on(root)
            .caption(p.title, ("sans-serif", TITLE_SIZE))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(p.x_label)
            .y_desc(p.y_label)
            .draw()?;
        let mut order: Vec<usize> = (0..p.series.len()).collect();
        order.sort_by_key(|&k| !p.series[k].0.starts_with("total"));
        for k in order {
            let (name, y) = &p.series[k];
            let (color, width) = if name.starts_with("total") {
                (RGBColor(120, 120, 120).mix(0.5), 4)
            } else {
                (TAB10[k % TAB10.len()].to_rgba(), 2)
            };
            chart
                .draw_series(LineSeries::new(
                    p.x.iter()
                        .zip(y)
                        .filter(|(a, b)| a.is_finite() && b.is_finite() && inside(**a))
                        .map(|(&a, &b)| (a, b)),
                    color.stroke_width(width),
                ))?
                .label(name.clone())
                .legend(move |(px, py)| {
                    PathElement::new(vec![(px, py), (px + 20, py)], color.stroke_width(width))
                });
        }
        for (label, y) in p.limits {
            chart
                .draw_series(DashedLineSeries::new(
                    [(x0, *y), (x1, *y)],
                    8,
                    5,
                    LIMIT.stroke_width(2),
                ))?
                .label(label.clone())
                .legend(|(px, py)| {
                    PathElement::new(vec![(px, py), (px + 20, py)], LIMIT.stroke_width(2))
                });
        }
        for (k, (label, x, y)) in points.into_iter().enumerate() {
            let color = TAB10[(p.series.len() + k) % TAB10.len()];
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((*x, *y))
                        + Circle::new((0, 0), POINT_RADIUS, color.filled())
                        + Circle::new((0, 0), POINT_RADIUS, BLACK.stroke_width(1)),
                ))?
                .label(label.clone())
                .legend(move |(px, py)| {
                    EmptyElement::at((px + 10, py))
                        + Circle::new((0, 0), POINT_RADIUS, color.filled())
                        + Circle::new((0, 0), POINT_RADIUS, BLACK.stroke_width(1))
                });
        }
        let grey = RGBColor(90, 90, 90);
        let font = ("sans-serif", 12)
            .into_font()
            .transform(FontTransform::Rotate270)
            .color(&grey)
            .pos(Pos::new(HPos::Right, VPos::Bottom));
        // events at the same time share one line and one label (a trigger and its line
        // stretch without delay), so that their labels are not drawn over each other
        let mut shown: Vec<(String, f64)> = Vec::new();
        for (label, t) in p
            .events
            .iter()
            .filter(|(_, t)| t.is_finite() && *t >= x0 && *t <= x1)
        {
            match shown.iter_mut().find(|(_, s)| s == t) {
                Some((l, _)) => {
                    l.push_str(", ");
                    l.push_str(label);
                }
                None => shown.push((label.clone(), *t)),
            }
        }
        for (label, t) in &shown {
            chart.draw_series(DashedLineSeries::new(
                [(*t, y0), (*t, y1)],
                4,
                4,
                grey.stroke_width(1),
            ))?;
            chart.draw_series(std::iter::once(Text::new(
                label.clone(),
                (*t, y1),
                font.clone(),
            )))?;
        }
        if p.series.len() < 2 && p.limits.is_empty() && p.points.is_empty() {
            return Ok(());
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_limits_and_windows_are_drawn() {
        let x: Vec<f64> = (0..=100).map(f64::from).collect();
        let series = vec![(
            "force".to_string(),
            x.iter().map(|t| (t - 50.0).abs()).collect(),
        )];
        let events = vec![
            ("drogue deploys".to_string(), 40.0),
            ("outside".to_string(), 90.0),
        ];
        let limits = vec![("limit 30 N".to_string(), 30.0)];
        let svg = line_plot(&Lines {
            events: &events,
            limits: &limits,
            window: Some((30.0, 60.0)),
            ..Lines::new("Zoom", "time [s]", "force [N]", &x, &series)
        })
        .unwrap_or_default();
        assert!(svg.contains("drogue deploys") && svg.contains("limit 30 N"));
        // The event outside the window is not drawn.
        assert!(!svg.contains("outside"));
        // Located points inside the window: a filled circle with a black rim and a legend
        // entry each, and they set the y range (the peak at 80 is above every sample); one
        // outside is not drawn. Events at the same time share one label.
        let points = vec![
            ("peak 80 N".to_string(), 50.5, 80.0),
            ("late peak".to_string(), 70.0, 90.0),
        ];
        let events = vec![("a".to_string(), 40.0), ("b".to_string(), 40.0)];
        let svg = line_plot(&Lines {
            events: &events,
            points: &points,
            window: Some((30.0, 60.0)),
            ..Lines::new("Zoom", "time [s]", "force [N]", &x, &series)
        })
        .unwrap_or_default();
        assert!(svg.contains("peak 80 N") && !svg.contains("late peak"));
        assert!(svg.contains(">\na, b\n</text>"), "{svg}");
        // two circles at the point (fill, rim) and two in the legend
        assert_eq!(svg.matches("<circle").count(), 4);
        assert!(svg.contains(">\n80.0\n</text>"), "{svg}");
        // An infinite range is refused, not drawn (plotters would loop).
        let bad = vec![("y".to_string(), vec![0.0, 1e308])];
        let x2 = [0.0, 1.0];
        let bad_limit = vec![("l".to_string(), -1e308)];
        assert!(
            line_plot(&Lines {
                limits: &bad_limit,
                ..Lines::new("t", "x", "y", &x2, &bad)
            })
            .is_err()
        );
    }
}
