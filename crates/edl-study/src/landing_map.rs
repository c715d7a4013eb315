//! The landing map of a study (`landing_map.svg`, plotters' SVG backend).
//!
//! A plan view in metres, east on x and north on y at equal scales
//! ([`crate::plots::equal_scale`]), about the launch site (or, without one, the mean landing
//! point): every position (landing points, ellipse outlines, zone rings, the nominal landing)
//! is mapped from its latitude and longitude into the azimuthal equidistant plane about that
//! origin ([`edl_core::tangent_plane::TangentPlane`]), so the picture is one consistent
//! projection. Drawn: the zones (recovery green, keep-out red, each ring outlined and named),
//! the ellipses (σ dashed-looking thin lines, requested probabilities solid; each labelled
//! with its name and normal probability at its northernmost vertex), the landing points (at
//! most [`crate::plots::LANDING_POINTS`], the first in run order) coloured by a metric from
//! blue (lowest) to red (highest), the nominal landing, the mean landing point, the launch site
//! and an arrow of the surface wind (pointing where the air moves to, 10 % of the map's width
//! long whatever the speed, labelled with the speed and the direction) in the upper left.

use plotters::prelude::*;

use crate::plots::equal_scale;

/// Everything on the map, in plane metres (east, north).
#[derive(Clone, Debug, Default)]
pub struct MapInput {
    /// Title.
    pub title: String,
    /// Whether the origin is the launch site (else the mean landing point).
    pub origin_is_site: bool,
    /// Landing points (east, north, colour value).
    pub points: Vec<(f64, f64, f64)>,
    /// The colour metric's name.
    pub color_metric: String,
    /// Ellipses: label and outline (σ ellipses have `sigma` true).
    pub ellipses: Vec<(String, bool, Vec<(f64, f64)>)>,
    /// Zones: name, recovery (else keep-out), rings.
    pub zones: Vec<(String, bool, Vec<Vec<(f64, f64)>>)>,
    /// The nominal landing.
    pub nominal: Option<(f64, f64)>,
    /// The mean landing point.
    pub mean: Option<(f64, f64)>,
    /// The surface wind (north, east) \[m/s\].
    pub wind: Option<(f64, f64)>,
}

fn colour(t: f64) -> RGBColor {
    // Blue (t = 0) through green-yellow to red (t = 1), linear in each channel pair.
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.5 {
        let u = t / 0.5;
        (40.0 + 60.0 * u, 80.0 + 120.0 * u, 220.0 - 160.0 * u)
    } else {
        let u = (t - 0.5) / 0.5;
        (100.0 + 130.0 * u, 200.0 - 160.0 * u, 60.0 - 30.0 * u)
    };
    RGBColor(r as u8, g as u8, b as u8)
}

/// The SVG text of the map.
pub fn landing_map(m: &MapInput) -> Result<String, String> {
    let fin = |&(e, n): &(f64, f64)| e.is_finite() && n.is_finite();
    let mut xs: Vec<(f64, f64)> = m.points.iter().map(|p| (p.0, p.1)).collect();
    for (_, _, ring) in &m.ellipses {
        xs.extend(ring.iter().copied());
    }
    for (_, _, rings) in &m.zones {
        for r in rings {
            xs.extend(r.iter().copied());
        }
    }
    xs.extend(m.nominal);
    xs.extend(m.mean);
    xs.push((0.0, 0.0));
    xs.retain(fin);
    let (mut e0, mut e1, mut n0, mut n1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(e, n) in &xs {
        e0 = e0.min(e);
        e1 = e1.max(e);
        n0 = n0.min(n);
        n1 = n1.max(n);
    }
    let pad = 0.06 * (e1 - e0).max(n1 - n0).max(10.0);
    let (e0, e1, n0, n1) = (e0 - pad, e1 + pad, n0 - pad, n1 + pad);
    if ![e0, e1, n0, n1].iter().all(|v| v.is_finite() && v.abs() < 1e9) {
        return Err("the landing map's extent is not finite or beyond 1e9 m".into());
    }
    let (vmin, vmax) = m
        .points
        .iter()
        .map(|p| p.2)
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let origin = if m.origin_is_site {
        "the launch site"
    } else {
        "the mean landing point"
    };
    let mut svg = String::new();
    let result: Result<(), Box<dyn std::error::Error>> = (|| {
        let root = SVGBackend::with_string(&mut svg, (900, 820)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(&m.title, ("sans-serif", 22))?;
        let build = |x: std::ops::Range<f64>, y: std::ops::Range<f64>| {
            ChartBuilder::on(&root)
                .margin(14)
                .x_label_area_size(45)
                .y_label_area_size(85)
                .build_cartesian_2d(x, y)
        };
        let (w, h) = build(0.0..1.0, 0.0..1.0)?.plotting_area().dim_in_pixel();
        let (x, y) = equal_scale((e0, e1), (n0, n1), (w, h));
        let (x0, x1, y1) = (x.start, x.end, y.end);
        let mut chart = build(x, y)?;
        chart
            .configure_mesh()
            .x_desc(format!("east of {origin} [m]"))
            .y_desc(format!("north of {origin} [m]"))
            .draw()?;
        for (name, recovery, rings) in &m.zones {
            let c = if *recovery {
                RGBColor(0, 150, 0)
            } else {
                RGBColor(210, 0, 0)
            };
            for ring in rings {
                let pts: Vec<(f64, f64)> = ring.iter().copied().filter(fin).collect();
                chart.draw_series(std::iter::once(Polygon::new(pts.clone(), c.mix(0.08).filled())))?;
                chart.draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(2))))?;
            }
            if let Some(top) = rings
                .first()
                .and_then(|r| r.iter().copied().filter(fin).max_by(|a, b| a.1.total_cmp(&b.1)))
            {
                let kind = if *recovery { "recovery" } else { "keep-out" };
                chart.draw_series(std::iter::once(Text::new(
                    format!("{name} ({kind})"),
                    top,
                    ("sans-serif", 14).into_font().color(&c),
                )))?;
            }
        }
        if !m.points.is_empty() {
            let span = (vmax - vmin).max(f64::MIN_POSITIVE);
            chart
                .draw_series(m.points.iter().filter(|p| fin(&(p.0, p.1))).map(|p| {
                    let t = if vmax > vmin { (p.2 - vmin) / span } else { 0.5 };
                    Circle::new((p.0, p.1), 2, colour(t).mix(0.6).filled())
                }))?
                .label(format!(
                    "landings ({}), colour: {} {} (blue) … {} (red)",
                    m.points.len(),
                    m.color_metric,
                    crate::output::fmt_sig(vmin),
                    crate::output::fmt_sig(vmax)
                ))
                .legend(|(px, py)| Circle::new((px + 10, py), 4, colour(0.5).filled()));
        }
        for (label, sigma, ring) in &m.ellipses {
            let c = if *sigma {
                RGBColor(90, 90, 90)
            } else {
                RGBColor(31, 80, 180)
            };
            let width = if *sigma { 1 } else { 2 };
            let pts: Vec<(f64, f64)> = ring.iter().copied().filter(fin).collect();
            if let Some(top) = pts.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1)) {
                chart.draw_series(std::iter::once(Text::new(
                    label.clone(),
                    top,
                    ("sans-serif", 13).into_font().color(&c),
                )))?;
            }
            chart.draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(width))))?;
        }
        let mark = |chart: &mut ChartContext<_, _>, p: (f64, f64), label: &str, c: RGBColor| {
            chart
                .draw_series(std::iter::once(Cross::new(p, 7, c.stroke_width(3))))
                .map(|s| {
                    s.label(label.to_string())
                        .legend(move |(px, py)| Cross::new((px + 10, py), 5, c.stroke_width(3)));
                })
        };
        if let Some(p) = m.nominal.filter(fin) {
            mark(&mut chart, p, "nominal landing", RGBColor(0, 0, 0))?;
        }
        if let Some(p) = m.mean.filter(fin) {
            mark(&mut chart, p, "mean landing point", RGBColor(31, 80, 180))?;
        }
        if m.origin_is_site {
            chart
                .draw_series(std::iter::once(TriangleMarker::new((0.0, 0.0), 8, RGBColor(200, 120, 0).filled())))?
                .label("launch site")
                .legend(|(px, py)| TriangleMarker::new((px + 10, py), 6, RGBColor(200, 120, 0).filled()));
        }
        if let Some((wn, we)) = m.wind.filter(fin) {
            let speed = wn.hypot(we);
            let len = 0.1 * (x1 - x0);
            let (ue, un) = if speed > 0.0 { (we / speed, wn / speed) } else { (0.0, 0.0) };
            let tail = (x0 + 0.08 * (x1 - x0), y1 - 0.08 * (x1 - x0));
            let head = (tail.0 + len * ue, tail.1 + len * un);
            let c = RGBColor(120, 0, 160);
            let barb = 0.25 * len;
            let side = |s: f64| {
                (
                    head.0 - barb * (ue * 0.866 - s * un * 0.5),
                    head.1 - barb * (un * 0.866 + s * ue * 0.5),
                )
            };
            chart.draw_series(std::iter::once(PathElement::new(vec![tail, head], c.stroke_width(3))))?;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![side(1.0), head, side(-1.0)],
                c.stroke_width(3),
            )))?;
            let towards = we.atan2(wn).to_degrees().rem_euclid(360.0);
            chart.draw_series(std::iter::once(Text::new(
                format!("surface wind {speed:.1} m/s towards {towards:.0}°"),
                (tail.0, tail.1 - 0.05 * (x1 - x0)),
                ("sans-serif", 14).into_font().color(&c),
            )))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerRight)
            .draw()?;
        root.present()?;
        Ok(())
    })();
    result.map_err(|e| e.to_string())?;
    Ok(svg)
}
