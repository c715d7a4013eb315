//! The landing map of a study (`landing_map.svg`, plotters' SVG backend).
//!
//! Two panels, an overview (launch site, nominal ground track, zones, the cloud of at most
//! [`OVERVIEW_POINTS`] landing points, the widest ellipse) and the landing area (the rest
//! below), each a plan view in metres, east on x and north on y at equal scales
//! ([`crate::plot::equal_scale`]), about the launch site (or, without one, the mean landing
//! point): every position (landing points, ellipse outlines, zone rings, the nominal landing)
//! is mapped from its latitude and longitude into the azimuthal equidistant plane about that
//! origin ([`edl_core::tangent_plane::TangentPlane`]), so the picture is one consistent
//! projection. Drawn: the zones (recovery green, keep-out red, each ring outlined and named),
//! the ellipses (σ dashed-looking thin lines, requested probabilities solid; each labelled
//! with its name and normal probability at its northernmost vertex), the landing points (at
//! most [`crate::plots::LANDING_POINTS`], the first in run order; a cloud of
//! [`crate::plot::Dots`], 65 % opaque) coloured by a metric from blue (lowest) to red
//! (highest), the nominal landing, the mean landing point, the launch site and an arrow of
//! the surface wind (pointing where the air moves to, 10 % of the map's width long whatever
//! the speed, labelled with the speed and the direction) in the upper left.

use plotters::prelude::*;

use crate::plot::{
    Dots, PlotResult, SvgArea, SvgChart, TITLE_SIZE, draw_legend, equal_scale, render_svg,
};

/// Most landing points drawn in the overview panel (every k-th of them).
pub const OVERVIEW_POINTS: usize = 2000;

/// An ellipse of the map.
#[derive(Clone, Debug, Default)]
pub struct MapEllipse {
    /// Its label.
    pub label: String,
    /// A σ ellipse (else a requested probability).
    pub sigma: bool,
    /// The outline (vertex 0 at the end of the major axis).
    pub outline: Vec<(f64, f64)>,
}

/// A zone of the map.
#[derive(Clone, Debug, Default)]
pub struct MapZone {
    /// Its name.
    pub name: String,
    /// The recovery zone (else a keep-out zone).
    pub recovery: bool,
    /// Its rings.
    pub rings: Vec<Vec<(f64, f64)>>,
}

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
    /// The ellipses.
    pub ellipses: Vec<MapEllipse>,
    /// The zones.
    pub zones: Vec<MapZone>,
    /// The nominal ground track.
    pub track: Vec<(f64, f64)>,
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

fn finite(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// A view rectangle [e0, e1] × [n0, n1].
type View = (f64, f64, f64, f64);

/// The padded extent of `points` (None without finite points).
fn extent(points: impl Iterator<Item = (f64, f64)>, pad: f64) -> Option<View> {
    let (mut e0, mut e1, mut n0, mut n1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut any = false;
    for p in points.filter(finite) {
        any = true;
        e0 = e0.min(p.0);
        e1 = e1.max(p.0);
        n0 = n0.min(p.1);
        n1 = n1.max(p.1);
    }
    if !any {
        return None;
    }
    let d = pad * (e1 - e0).max(n1 - n0).max(100.0);
    let v = (e0 - d, e1 + d, n0 - d, n1 + d);
    [v.0, v.1, v.2, v.3]
        .iter()
        .all(|x| x.is_finite() && x.abs() < 1e9)
        .then_some(v)
}

/// A polygon clipped to a view (Sutherland–Hodgman against the four edges), so that a zone
/// larger than the view is drawn inside the plotting area only.
pub fn clip_to_view(ring: &[(f64, f64)], v: View) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = ring.iter().copied().filter(finite).collect();
    // Each edge: inside test and intersection of segment a–b with the edge line.
    let edges: [(usize, f64, bool); 4] = [
        (0, v.0, true),
        (0, v.1, false),
        (1, v.2, true),
        (1, v.3, false),
    ];
    for (axis, c, keep_above) in edges {
        let coord = |p: (f64, f64)| if axis == 0 { p.0 } else { p.1 };
        let inside = |p: (f64, f64)| {
            if keep_above {
                coord(p) >= c
            } else {
                coord(p) <= c
            }
        };
        let cut = |a: (f64, f64), b: (f64, f64)| {
            let t = (c - coord(a)) / (coord(b) - coord(a));
            (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
        };
        let input = std::mem::take(&mut out);
        let Some(&last) = input.last() else {
            return out;
        };
        let mut prev = last;
        for &p in &input {
            match (inside(prev), inside(p)) {
                (true, true) => out.push(p),
                (true, false) => out.push(cut(prev, p)),
                (false, true) => {
                    out.push(cut(prev, p));
                    out.push(p);
                }
                (false, false) => {}
            }
            prev = p;
        }
    }
    if let Some(&first) = out.first() {
        out.push(first);
    }
    out
}

fn draw_panel(
    area: &SvgArea<'_>,
    dots: &mut Dots,
    m: &MapInput,
    view: View,
    detail: bool,
) -> PlotResult {
    let origin = if m.origin_is_site {
        "the launch site"
    } else {
        "the mean landing point"
    };
    let caption = if detail { "landing area" } else { "overview" };
    let build = |x: std::ops::Range<f64>, y: std::ops::Range<f64>| {
        ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(75)
            .build_cartesian_2d(x, y)
    };
    let (w, h) = build(0.0..1.0, 0.0..1.0)?.plotting_area().dim_in_pixel();
    let (x, y) = equal_scale((view.0, view.1), (view.2, view.3), (w, h));
    let v: View = (x.start, x.end, y.start, y.end);
    let mut chart = build(x, y)?;
    chart
        .configure_mesh()
        .x_desc(format!("east of {origin} [m]"))
        .y_desc(format!("north of {origin} [m]"))
        .x_labels(6)
        .y_labels(8)
        .draw()?;
    let inside = |p: &(f64, f64)| p.0 >= v.0 && p.0 <= v.1 && p.1 >= v.2 && p.1 <= v.3;
    for MapZone {
        name,
        recovery,
        rings,
    } in &m.zones
    {
        let c = if *recovery {
            RGBColor(0, 150, 0)
        } else {
            RGBColor(210, 0, 0)
        };
        let mut label_at: Option<(f64, f64)> = None;
        for ring in rings {
            let pts = clip_to_view(ring, v);
            if pts.len() < 3 {
                continue;
            }
            chart.draw_series(std::iter::once(Polygon::new(
                pts.clone(),
                c.mix(0.08).filled(),
            )))?;
            chart.draw_series(std::iter::once(PathElement::new(
                pts.clone(),
                c.stroke_width(2),
            )))?;
            if label_at.is_none() {
                label_at = pts.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
            }
        }
        if let Some(top) = label_at {
            let kind = if *recovery {
                "recovery zone"
            } else {
                "keep-out zone"
            };
            let dy = 0.02 * (v.3 - v.2);
            chart.draw_series(std::iter::once(Text::new(
                format!("{name} ({kind})"),
                (top.0, top.1 - dy),
                ("sans-serif", 13).into_font().color(&c),
            )))?;
        }
    }
    if !detail && m.track.len() >= 2 {
        let c = RGBColor(230, 170, 0);
        chart
            .draw_series(std::iter::once(PathElement::new(
                m.track
                    .iter()
                    .copied()
                    .filter(finite)
                    .filter(inside)
                    .collect::<Vec<_>>(),
                c.stroke_width(2),
            )))?
            .label("nominal ground track")
            .legend(move |(px, py)| {
                PathElement::new(vec![(px, py), (px + 20, py)], c.stroke_width(2))
            });
    }
    let (vmin, vmax) = m
        .points
        .iter()
        .map(|p| p.2)
        .filter(|x| x.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    if !m.points.is_empty() {
        let span = (vmax - vmin).max(f64::MIN_POSITIVE);
        let radius = if detail { 2 } else { 1 };
        // The overview shows the cloud's place and shape: every k-th point, at most
        // OVERVIEW_POINTS of them.
        let stride = if detail {
            1
        } else {
            m.points.len().div_ceil(OVERVIEW_POINTS).max(1)
        };
        let points = m
            .points
            .iter()
            .step_by(stride)
            .filter(|p| finite(&(p.0, p.1)) && inside(&(p.0, p.1)))
            .map(|p| {
                let t = if vmax > vmin {
                    (p.2 - vmin) / span
                } else {
                    0.5
                };
                (chart.backend_coord(&(p.0, p.1)), Some(colour(t)))
            });
        dots.add(area, points, radius, colour(0.5), 0.65)?;
        if detail {
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())?
                .label(format!(
                    "{} landings, colour {}: {} (blue) to {} (red)",
                    m.points.len(),
                    m.color_metric,
                    crate::output::fmt_sig(vmin),
                    crate::output::fmt_sig(vmax)
                ))
                .legend(|(px, py)| Circle::new((px + 10, py), 4, colour(0.5).filled()));
        }
    }
    let half = |ring: &Vec<(f64, f64)>| ring.len() / 2;
    for (k, e) in m.ellipses.iter().enumerate() {
        let (label, sigma, ring) = (&e.label, &e.sigma, &e.outline);
        if !detail && k + 1 != m.ellipses.len() {
            continue; // the overview draws only the last (widest requested) ellipse
        }
        let c = if *sigma {
            RGBColor(100, 100, 100)
        } else {
            RGBColor(31, 80, 180)
        };
        let pts: Vec<(f64, f64)> = ring.iter().copied().filter(finite).collect();
        chart.draw_series(std::iter::once(PathElement::new(
            pts.clone(),
            c.stroke_width(if *sigma { 1 } else { 2 }),
        )))?;
        if detail {
            // σ labels at one end of the major axis, the probabilities at the other.
            let at = if *sigma {
                pts.first()
            } else {
                pts.get(half(&pts))
            };
            if let Some(&p) = at {
                chart.draw_series(std::iter::once(Text::new(
                    label.clone(),
                    p,
                    ("sans-serif", 12).into_font().color(&c),
                )))?;
            }
        }
    }
    let mark = |chart: &mut SvgChart<'_, '_>, p: (f64, f64), label: &str, c: RGBColor| {
        chart
            .draw_series(std::iter::once(Cross::new(p, 6, c.stroke_width(3))))
            .map(|s| {
                s.label(label.to_string())
                    .legend(move |(px, py)| Cross::new((px + 10, py), 5, c.stroke_width(3)));
            })
    };
    if let Some(p) = m.nominal.filter(finite).filter(inside) {
        mark(&mut chart, p, "nominal landing", RGBColor(0, 0, 0))?;
    }
    if let Some(p) = m.mean.filter(finite).filter(inside) {
        mark(&mut chart, p, "mean landing point", RGBColor(31, 80, 180))?;
    }
    if m.origin_is_site && inside(&(0.0, 0.0)) {
        let c = RGBColor(200, 120, 0);
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                8,
                c.filled(),
            )))?
            .label("launch site")
            .legend(move |(px, py)| TriangleMarker::new((px + 10, py), 6, c.filled()));
    }
    if let (true, Some((wn, we))) = (detail, m.wind.filter(finite)) {
        let speed = wn.hypot(we);
        let len = 0.12 * (v.1 - v.0);
        let (ue, un) = if speed > 0.0 {
            (we / speed, wn / speed)
        } else {
            (0.0, 0.0)
        };
        let tail = (v.0 + 0.1 * (v.1 - v.0), v.3 - 0.12 * (v.1 - v.0));
        let head = (tail.0 + len * ue, tail.1 + len * un);
        let c = RGBColor(120, 0, 160);
        let barb = 0.3 * len;
        let side = |s: f64| {
            (
                head.0 - barb * (ue * 0.866 - s * un * 0.5),
                head.1 - barb * (un * 0.866 + s * ue * 0.5),
            )
        };
        chart.draw_series(std::iter::once(PathElement::new(
            vec![tail, head],
            c.stroke_width(3),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![side(1.0), head, side(-1.0)],
            c.stroke_width(3),
        )))?;
        let towards = we.atan2(wn).to_degrees().rem_euclid(360.0);
        chart.draw_series(std::iter::once(Text::new(
            format!("surface wind {speed:.1} m/s, towards {towards:.0}°"),
            (v.0 + 0.03 * (v.1 - v.0), v.3 - 0.02 * (v.3 - v.2)),
            ("sans-serif", 13).into_font().color(&c),
        )))?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::LowerRight)
}

/// The SVG text of the map: an overview (launch site, ground track, zones, the cloud and its
/// widest ellipse) beside the landing area (points coloured, every ellipse labelled, the
/// zones clipped to it, nominal and mean landing, the surface wind).
pub fn landing_map(m: &MapInput) -> Result<String, String> {
    let cloud = || {
        m.points
            .iter()
            .map(|p| (p.0, p.1))
            .chain(m.ellipses.iter().flat_map(|e| e.outline.iter().copied()))
            .chain(m.nominal)
            .chain(m.mean)
    };
    let zoom = extent(cloud(), 0.08).ok_or("no finite landing point")?;
    let overview = extent(
        cloud()
            .chain(
                m.zones
                    .iter()
                    .flat_map(|z| z.rings.iter().flatten().copied()),
            )
            .chain(m.track.iter().copied())
            .chain(m.origin_is_site.then_some((0.0, 0.0))),
        0.05,
    )
    .ok_or("no finite landing point")?;
    render_svg((1500, 760), |root, dots| {
        let root = root.titled(&m.title, ("sans-serif", TITLE_SIZE))?;
        let (left, right) = root.split_horizontally(700);
        draw_panel(&left, dots, m, overview, false)?;
        draw_panel(&right, dots, m, zoom, true)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_part_inside() {
        // A 10 × 10 square clipped to [5, 20] × [−5, 5]: the 5 × 5 quarter inside.
        let sq = vec![
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 10.0),
            (0.0, 10.0),
            (0.0, 0.0),
        ];
        let c = clip_to_view(&sq, (5.0, 20.0, -5.0, 5.0));
        let area: f64 = c
            .windows(2)
            .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
            .sum::<f64>()
            / 2.0;
        assert!((area - 25.0).abs() < 1e-9, "{area} {c:?}");
        assert!(c.iter().all(|p| p.0 >= 5.0 - 1e-12 && p.1 <= 5.0 + 1e-12));
        assert!(clip_to_view(&sq, (20.0, 30.0, 0.0, 1.0)).is_empty());
    }

    #[test]
    fn map_draws_its_parts() {
        let m = MapInput {
            title: "t".into(),
            origin_is_site: true,
            points: vec![
                (1000.0, 2000.0, 1.0),
                (1500.0, 2500.0, 2.0),
                (1200.0, 1800.0, 3.0),
            ],
            color_metric: "landing.speed_m_s".into(),
            ellipses: vec![MapEllipse {
                label: "1σ (39.3 %)".into(),
                sigma: true,
                outline: vec![(900.0, 1900.0), (1600.0, 2600.0), (900.0, 1900.0)],
            }],
            zones: vec![MapZone {
                name: "sea".into(),
                recovery: true,
                rings: vec![vec![
                    (0.0, 0.0),
                    (5000.0, 0.0),
                    (5000.0, 5000.0),
                    (0.0, 0.0),
                ]],
            }],
            track: vec![(0.0, 0.0), (1200.0, 2200.0)],
            nominal: Some((1200.0, 2200.0)),
            mean: Some((1233.0, 2100.0)),
            wind: Some((3.0, 4.0)),
        };
        let svg = landing_map(&m).unwrap();
        for s in [
            "overview",
            "landing area",
            "launch site",
            "sea (recovery zone)",
            "1σ (39.3 %)",
            "surface wind 5.0 m/s, towards 53°",
            "nominal landing",
        ] {
            assert!(svg.contains(s), "{s}");
        }
    }
}
