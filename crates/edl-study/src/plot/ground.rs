//! Ground plots: east on x, north on y, in metres from the launch site (the simulator's
//! `east_m`/`north_m`), with equal scales on both axes (one metre is as many pixels east as
//! north, so a circle looks round): the ranges are widened about their centres to the aspect
//! of the plotting area. The launch site (the origin) is always marked. A track (a line), a
//! cloud of points (landing points) and labelled marks (deployments, landing) can be drawn.

use plotters::prelude::*;

use super::{MAX_AXIS, TAB10, TITLE_SIZE, draw_legend, range_of, render_svg};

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
    render_svg((820, 760), |root, dots| {
        let root = root.titled(title, ("sans-serif", TITLE_SIZE))?;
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
            dots.add(
                &root,
                cloud.iter().map(|p| (chart.backend_coord(p), None)),
                2,
                BLUE,
                0.35,
            )?;
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())?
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
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
