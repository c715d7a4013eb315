//! One plotting module for everything edl draws (plotters, SVG backend, rendered into a
//! string): the single-run and study plots of edl-study and the validation report of
//! `cargo xtask validate`. One plot kind per file:
//!
//! - [`line`](mod@line): time histories (one or more series against a common x), with vertical event
//!   markers (deployment, line stretch, full opening, landing ...) and horizontal limit lines
//!   (a stage's force limit), located points (a peak between the samples), optionally zoomed
//!   to an x window (one opening).
//! - [`histogram`](mod@histogram): the distribution of a metric, ⌈2 n^(1/3)⌉ bins (Rice's rule, at most 60),
//!   with labelled vertical markers (limit, percentiles).
//! - [`scatter`]: panels of one metric against each input, in a grid.
//! - [`ground`]: plan views at equal scales (a ground track, landing points).
//! - [`heat_map`](mod@heat_map): a grid search's objective over two axes, the feasible region outlined and
//!   the optimum marked.
//! - [`panels`]: stacked panels of lines and reference markers with an optional log axis (the
//!   validation report).
//!
//! Common to all (this file): the palette, the axis ranges ([`range_of`]: plotters loops for
//! ever on an infinite range, so every axis goes through it), the SVG canvas
//! (`render_svg`: white, rendered into a string, plotters' errors made text), the legend
//! box (`draw_legend`), clouds of points ([`Dots`]), the provenance stamp and file names.
//! Deterministic: the same data give the same bytes (no timestamps, fixed sizes, fixed
//! colours).
//!
//! Clouds of points (scatter panels, landing points) are not drawn with plotters' `Circle`,
//! which writes seven attributes per point (colour, opacity, stroke, stroke width: about 90
//! bytes and 6 700 instructions each): [`Dots`] writes one `<g>` per cloud holding the common
//! fill and opacity, and a bare `<circle cx cy r/>` per point (about 30 bytes), at the place
//! of the drawing order where the cloud was added (a placeholder text that is replaced once
//! plotters has finished). Each point is still its own circle, so overlapping points still
//! darken where runs crowd together. Coordinates are whole pixels, as plotters draws them.

pub mod ground;
pub mod heat_map;
pub mod histogram;
pub mod line;
pub mod panels;
pub mod scatter;

pub use ground::{GroundMark, equal_scale, ground_plot};
pub use heat_map::{HeatMap, heat_map};
pub use histogram::histogram;
pub use line::{Lines, Located, line_plot};
pub use scatter::scatter_panels;

use std::fmt::Write as _;

use plotters::coord::Shift;
use plotters::prelude::*;

/// What a plot's drawing closure returns (plotters' errors are boxed, then made text).
pub(crate) type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// The whole canvas of an SVG plot, in pixels.
pub(crate) type SvgArea<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A chart with two linear `f64` axes on the SVG canvas.
pub(crate) type SvgChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Renders a plot of `size` pixels: `draw` paints on a white canvas (and may add clouds of
/// points to the [`Dots`] it is given); returns the SVG text, or plotters' error as text.
pub(crate) fn render_svg(
    size: (u32, u32),
    draw: impl FnOnce(&SvgArea<'_>, &mut Dots) -> PlotResult,
) -> Result<String, String> {
    let mut svg = String::new();
    let mut dots = Dots::default();
    let result: PlotResult = (|| {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root, &mut dots)?;
        root.present()?;
        Ok(())
    })();
    result.map_err(|e| e.to_string())?;
    Ok(dots.insert_into(svg))
}

/// Draws the legend of `chart`'s labelled series at `position`: a white box, 85 % opaque,
/// with a black border, in plotters' default 12-pixel font.
pub(crate) fn draw_legend<'a, 'b: 'a>(
    chart: &mut SvgChart<'a, 'b>,
    position: SeriesLabelPosition,
) -> PlotResult {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Clouds of points written as one SVG group each (module docs). A cloud is added with
/// `Dots::add` where it belongs in the drawing order; `render_svg` puts it in place.
#[derive(Debug, Default)]
pub struct Dots {
    /// (placeholder text, the group's SVG text) per cloud.
    clouds: Vec<(String, String)>,
}

/// One point of a cloud: its pixel on the canvas and its own fill (None: the cloud's).
pub type Dot = ((i32, i32), Option<RGBColor>);

/// `#rrggbb` of a colour.
fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

impl Dots {
    /// Adds a cloud of `points` (pixels of the canvas `area` belongs to) drawn as filled
    /// circles of `radius` pixels in `fill` (each point's own colour where it has one) at
    /// `opacity`, at this place of the drawing order of `area`.
    pub(crate) fn add(
        &mut self,
        area: &SvgArea<'_>,
        points: impl Iterator<Item = Dot>,
        radius: u32,
        fill: RGBColor,
        opacity: f64,
    ) -> PlotResult {
        let key = format!("edl-dots-{}-of-this-plot", self.clouds.len());
        area.draw_text(&key, &("sans-serif", 1).into_font().color(&BLACK), (0, 0))?;
        let mut g = format!(
            "<g fill=\"{}\" fill-opacity=\"{opacity}\" stroke=\"none\">",
            hex(fill)
        );
        for ((x, y), own) in points {
            let _ = write!(g, "<circle cx=\"{x}\" cy=\"{y}\" r=\"{radius}\"");
            if let Some(c) = own.filter(|c| *c != fill) {
                let _ = write!(g, " fill=\"{}\"", hex(c));
            }
            g.push_str("/>");
        }
        g.push_str("</g>");
        self.clouds.push((key, g));
        Ok(())
    }

    /// `svg` with each cloud's placeholder text element replaced by the cloud.
    fn insert_into(self, mut svg: String) -> String {
        const CLOSE: &str = "</text>";
        for (key, g) in self.clouds {
            let Some(at) = svg.find(&key) else { continue };
            let (Some(start), Some(end)) = (svg[..at].rfind("<text"), svg[at..].find(CLOSE)) else {
                continue;
            };
            svg.replace_range(start..at + end + CLOSE.len(), &g);
        }
        svg
    }
}

/// Line colours (the "tab10" palette: distinct, none too pale on white).
pub const TAB10: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The colour of limit lines (envelope limits): red.
pub const LIMIT: RGBColor = RGBColor(200, 0, 0);

/// Font size of plot titles.
pub const TITLE_SIZE: u32 = 22;

/// A labelled position on an axis: an event time, a limit, a percentile.
pub type Marker = (String, f64);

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

/// File-name form of a metric name.
pub fn file_stem(metric: &str) -> String {
    metric
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect::<String>()
        .trim_matches('_')
        .to_string()
}

/// The largest magnitude of an axis end: beyond it, plotters' tick search can overflow.
pub const MAX_AXIS: f64 = 1e300;

/// The padded axis range of the finite `values` (non-finite ones are not drawn), or why there
/// is none that can be drawn: the span or the padded ends are not finite, or lie beyond
/// ±[`MAX_AXIS`].
pub fn range_of<'a>(values: impl Iterator<Item = &'a f64>) -> Result<(f64, f64), String> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinite_ranges_are_refused_and_non_finite_values_skipped() {
        assert!(range_of([-1.7e308, 1.7e308].iter()).is_err());
        let (a, b) = range_of([f64::NAN, 1.0, 3.0].iter()).unwrap_or_default();
        assert!((a - 0.94).abs() < 1e-15 && (b - 3.06).abs() < 1e-15);
        // A constant: padded by 0.05 % of its magnitude (+1e-9) about it.
        let (a, b) = range_of([2.0, 2.0].iter()).unwrap_or_default();
        assert!((a - (2.0 - 1e-3 - 1e-9)).abs() < 1e-15 && (b - (2.0 + 1e-3 + 1e-9)).abs() < 1e-15);
    }

    #[test]
    fn clouds_replace_their_placeholders_in_the_drawing_order() {
        let svg = render_svg((100, 80), |root, dots| {
            dots.add(
                root,
                [((10, 20), None), ((30, 40), Some(RGBColor(255, 0, 0)))].into_iter(),
                2,
                RGBColor(0, 0, 255),
                0.4,
            )?;
            root.draw_text(
                "after",
                &("sans-serif", 12).into_font().color(&BLACK),
                (5, 5),
            )?;
            Ok(())
        })
        .unwrap_or_default();
        let cloud = "<g fill=\"#0000FF\" fill-opacity=\"0.4\" stroke=\"none\">\
                     <circle cx=\"10\" cy=\"20\" r=\"2\"/>\
                     <circle cx=\"30\" cy=\"40\" r=\"2\" fill=\"#FF0000\"/></g>";
        let at = svg.find(cloud).unwrap_or(usize::MAX);
        assert!(at < svg.find("after").unwrap_or(0), "{svg}");
        assert!(!svg.contains("edl-dots") && svg.matches("<text").count() == 1);
    }

    #[test]
    fn stamps_go_after_the_opening_tag() {
        let s = stamp("<svg a=\"1\">x</svg>".into(), "edl_version=1 -- y");
        assert_eq!(s, "<svg a=\"1\">\n<!-- edl_version=1 - - y -->x</svg>");
        assert_eq!(
            file_stem("stages[drogue].peak_force.force_N"),
            "stages_drogue__peak_force_force_N"
        );
    }
}
