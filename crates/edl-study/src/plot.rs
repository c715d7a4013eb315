//! One plotting module for everything edl draws (plotters, SVG backend, rendered into a
//! string): the single-run and study plots of edl-study and the validation report of
//! `cargo xtask validate`. One plot kind per file:
//!
//! - [`line`](mod@line): time histories (one or more series against a common x), with vertical event
//!   markers (deployment, line stretch, full opening, landing ...) and horizontal limit lines
//!   (a stage's force limit), optionally zoomed to an x window (one opening).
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
//! ever on an infinite range, so every axis goes through it), the provenance stamp and file
//! names. Deterministic: the same data give the same bytes (no timestamps, fixed sizes, fixed
//! colours).

pub mod ground;
pub mod heat_map;
pub mod histogram;
pub mod line;
pub mod panels;
pub mod scatter;

pub use ground::{GroundMark, equal_scale, ground_plot};
pub use heat_map::{HeatMap, heat_map};
pub use histogram::histogram;
pub use line::{Lines, line_plot};
pub use scatter::scatter_panels;

use plotters::style::RGBColor;

/// What a plot's drawing closure returns (plotters' errors are boxed, then made text).
pub(crate) type PlotResult = Result<(), Box<dyn std::error::Error>>;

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
    fn stamps_go_after_the_opening_tag() {
        let s = stamp("<svg a=\"1\">x</svg>".into(), "edl_version=1 -- y");
        assert_eq!(s, "<svg a=\"1\">\n<!-- edl_version=1 - - y -->x</svg>");
        assert_eq!(
            file_stem("stages[drogue].peak_force.force_N"),
            "stages_drogue__peak_force_force_N"
        );
    }
}
