//! Heat maps of a grid search: the objective (colour) over two chosen axes of the grid. Each
//! grid point is a cell whose edges lie half-way to its neighbours (the axes need not be
//! uniform); the colour runs linearly from dark blue (the smallest value) through teal to
//! yellow (the largest), with a colour bar; a point without a value (a failed run) is grey.
//! The feasible region is outlined in black (every edge between a feasible cell and an
//! infeasible one or the border), and the optimum is marked with a red cross and labelled.
//! Where the grid has more than two axes, the caller chooses the slice (the others at the
//! optimum's values).

use plotters::prelude::*;

use super::{TITLE_SIZE, draw_legend, range_of, render_svg};

/// What a heat map shows. `z`, `feasible`: row-major, `z[iy * xs.len() + ix]`.
#[derive(Debug, Clone, Copy)]
pub struct HeatMap<'a> {
    /// Title (with the study's name).
    pub title: &'a str,
    /// A second, smaller title line (the values the other axes are held at).
    pub subtitle: &'a str,
    /// x-axis label with unit.
    pub x_label: &'a str,
    /// y-axis label with unit.
    pub y_label: &'a str,
    /// The colour's label with unit.
    pub z_label: &'a str,
    /// The x axis's values, increasing.
    pub xs: &'a [f64],
    /// The y axis's values, increasing.
    pub ys: &'a [f64],
    /// The value at each point (None: no value).
    pub z: &'a [Option<f64>],
    /// Whether each point is feasible.
    pub feasible: &'a [bool],
    /// The optimum (x, y) and its label.
    pub optimum: Option<(f64, f64, &'a str)>,
}

/// The colour of `f` in [0, 1]: dark blue → teal → yellow, linear in each half.
pub fn colour(f: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 3] = [
        (50.0, 30.0, 120.0),
        (30.0, 150.0, 140.0),
        (250.0, 230.0, 40.0),
    ];
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (a, b, t) = if f < 0.5 {
        (STOPS[0], STOPS[1], 2.0 * f)
    } else {
        (STOPS[1], STOPS[2], 2.0 * f - 1.0)
    };
    let mix = |p: f64, q: f64| (p + (q - p) * t).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The cell edges of axis values: half-way between neighbours, half a step beyond the ends.
fn edges(v: &[f64]) -> Vec<f64> {
    match v {
        [] => Vec::new(),
        [only] => vec![
            only - 0.5 * only.abs().max(1.0),
            only + 0.5 * only.abs().max(1.0),
        ],
        _ => {
            let n = v.len();
            let mut e = Vec::with_capacity(n + 1);
            e.push(v[0] - 0.5 * (v[1] - v[0]));
            e.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
            e
        }
    }
}

/// Draws a heat map; returns the SVG text, or why it cannot be drawn.
pub fn heat_map(h: &HeatMap<'_>) -> Result<String, String> {
    let (nx, ny) = (h.xs.len(), h.ys.len());
    if nx == 0 || ny == 0 || h.z.len() != nx * ny || h.feasible.len() != nx * ny {
        return Err(format!(
            "a heat map needs {nx} × {ny} values, not {} (and as many feasibility flags)",
            h.z.len()
        ));
    }
    let (ex, ey) = (edges(h.xs), edges(h.ys));
    let (x0, x1) = range_of([ex[0], ex[nx]].iter())?;
    let (y0, y1) = range_of([ey[0], ey[ny]].iter())?;
    let values: Vec<f64> = h.z.iter().flatten().copied().collect();
    let (zmin, zmax) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| {
            (a.min(z), b.max(z))
        });
    let span = if zmax > zmin { zmax - zmin } else { 1.0 };
    render_svg((900, 620), |root, _| {
        let root = root.titled(h.title, ("sans-serif", TITLE_SIZE))?;
        let root = root.titled(h.subtitle, ("sans-serif", 14))?;
        let (main, bar) = root.split_horizontally(780);
        let mut chart = ChartBuilder::on(&main)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(h.x_label)
            .y_desc(h.y_label)
            .draw()?;
        chart.draw_series((0..ny).flat_map(|iy| {
            let (ex, ey) = (&ex, &ey);
            (0..nx).map(move |ix| {
                let fill = match h.z[iy * nx + ix] {
                    Some(z) if zmin.is_finite() => colour((z - zmin) / span),
                    _ => RGBColor(200, 200, 200),
                };
                Rectangle::new([(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])], fill.filled())
            })
        }))?;
        // The outline: edges between a feasible cell and an infeasible one (or the border).
        let feasible = |ix: isize, iy: isize| {
            ix >= 0
                && iy >= 0
                && (ix as usize) < nx
                && (iy as usize) < ny
                && h.feasible[iy as usize * nx + ix as usize]
        };
        let mut outline = Vec::new();
        for iy in 0..ny {
            for ix in 0..nx {
                let (i, j) = (ix as isize, iy as isize);
                if !feasible(i, j) {
                    continue;
                }
                let (xa, xb, ya, yb) = (ex[ix], ex[ix + 1], ey[iy], ey[iy + 1]);
                for (open, seg) in [
                    (!feasible(i - 1, j), [(xa, ya), (xa, yb)]),
                    (!feasible(i + 1, j), [(xb, ya), (xb, yb)]),
                    (!feasible(i, j - 1), [(xa, ya), (xb, ya)]),
                    (!feasible(i, j + 1), [(xa, yb), (xb, yb)]),
                ] {
                    if open {
                        outline.push(seg);
                    }
                }
            }
        }
        let n_outline = outline.len();
        for (k, seg) in outline.into_iter().enumerate() {
            let s = chart.draw_series(LineSeries::new(seg, BLACK.stroke_width(3)))?;
            if k + 1 == n_outline {
                s.label("feasible region").legend(|(px, py)| {
                    PathElement::new(vec![(px, py), (px + 20, py)], BLACK.stroke_width(3))
                });
            }
        }
        if let Some((x, y, label)) = h.optimum {
            let red = RGBColor(220, 0, 0);
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((x, y))
                        + Cross::new((0, 0), 9, red.stroke_width(4))
                        + Text::new(label.to_string(), (11, -16), ("sans-serif", 15)),
                ))?
                .label("optimum")
                .legend(move |(px, py)| Cross::new((px + 10, py), 5, red.stroke_width(3)));
        }
        if n_outline > 0 || h.optimum.is_some() {
            draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        }
        // The colour bar: 50 steps from the smallest value (bottom) to the largest (top).
        if zmin.is_finite() {
            let mut bar = ChartBuilder::on(&bar)
                .caption(h.z_label, ("sans-serif", 11))
                .margin_top(12)
                .margin_bottom(57)
                .margin_right(50)
                .y_label_area_size(0)
                .right_y_label_area_size(10)
                .build_cartesian_2d(0.0..1.0, zmin..zmin + span)?;
            bar.draw_series((0..50).map(|k| {
                let (a, b) = (f64::from(k) / 50.0, f64::from(k + 1) / 50.0);
                Rectangle::new(
                    [(0.0, zmin + a * span), (1.0, zmin + b * span)],
                    colour(0.5 * (a + b)).filled(),
                )
            }))?;
            // The ends of the bar labelled: the largest value at its top, the smallest at
            // its bottom.
            bar.draw_series([(zmax, zmin + span), (zmin, zmin)].map(|(value, at)| {
                Text::new(crate::output::fmt_sig(value), (0.0, at), ("sans-serif", 12))
            }))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_edges_and_the_outline() {
        assert_eq!(colour(0.0), RGBColor(50, 30, 120));
        assert_eq!(colour(0.5), RGBColor(30, 150, 140));
        assert_eq!(colour(1.0), RGBColor(250, 230, 40));
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        let z = [Some(1.0), Some(2.0), None, Some(4.0)];
        let grid = HeatMap {
            title: "Grid",
            subtitle: "c at d = 1",
            x_label: "a [m]",
            y_label: "b [m]",
            z_label: "c [m/s]",
            xs: &[1.0, 2.0],
            ys: &[10.0, 20.0],
            z: &z,
            feasible: &[true, true, false, false],
            optimum: Some((1.0, 10.0, "optimum: c = 1")),
        };
        let svg = heat_map(&grid).unwrap_or_default();
        assert!(svg.contains("feasible region") && svg.contains("optimum: c = 1"));
        // One value short of the 2 × 2 grid: refused.
        assert!(heat_map(&HeatMap { z: &z[..3], ..grid }).is_err());
    }
}
