//! Histograms: the distribution of a metric over the runs, with ⌈2 n^(1/3)⌉ equal bins
//! (Rice's rule, at most 60) over the padded range of the values, labelled vertical markers
//! (percentiles) in the palette's colours and limits as red lines; each marker's label is its
//! legend entry (a limit's label carries P(exceed) and its interval).

use plotters::prelude::*;

use super::{LIMIT, Marker, TAB10, TITLE_SIZE, draw_legend, range_of, render_svg};

/// The number of bins for `n` values (Rice's rule, 1 to 60).
pub fn bins(n: usize) -> usize {
    ((2.0 * (n.max(1) as f64).cbrt()).ceil() as usize).clamp(1, 60)
}

/// A histogram of `values` with `markers` (percentiles) and `limits`; the x range also holds
/// the markers and limits. Returns the SVG text.
pub fn histogram(
    title: &str,
    x_label: &str,
    values: &[f64],
    markers: &[Marker],
    limits: &[Marker],
) -> Result<String, String> {
    let bins = bins(values.len());
    let (lo, hi) = range_of(values.iter())?;
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for &v in values.iter().filter(|v| v.is_finite()) {
        let b = (((v - lo) / width).floor().max(0.0) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let (x0, x1) = range_of(
        [lo, hi]
            .iter()
            .chain(markers.iter().chain(limits).map(|(_, x)| x)),
    )?;
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.08;
    render_svg((900, 540), |root, _| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", TITLE_SIZE))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, 0.0..top)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("runs")
            .draw()?;
        chart.draw_series(counts.iter().enumerate().map(|(b, &c)| {
            let x0 = lo + b as f64 * width;
            Rectangle::new([(x0, 0.0), (x0 + width, c as f64)], BLUE.mix(0.55).filled())
        }))?;
        let styled = markers
            .iter()
            .enumerate()
            .map(|(k, m)| (m, TAB10[(k + 1) % TAB10.len()].to_rgba(), 2))
            .chain(limits.iter().map(|m| (m, LIMIT.to_rgba(), 3)));
        for ((label, x), color, w) in styled {
            chart
                .draw_series(LineSeries::new(
                    vec![(*x, 0.0), (*x, top)],
                    color.stroke_width(w),
                ))?
                .label(label.clone())
                .legend(move |(px, py)| {
                    PathElement::new(vec![(px, py), (px + 20, py)], color.stroke_width(w))
                });
        }
        if markers.is_empty() && limits.is_empty() {
            return Ok(());
        }
        draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_follow_rices_rule_and_limits_are_drawn() {
        // ⌈2 · 1000^(1/3)⌉ = 20; ⌈2 · 10^(1/3)⌉ = ⌈4.31⌉ = 5; capped at 60.
        assert_eq!((bins(1000), bins(10), bins(10_000_000)), (20, 5, 60));
        assert!(histogram("h", "x", &[-1.7e308, 1.7e308], &[], &[]).is_err());
        let v: Vec<f64> = (0..100).map(f64::from).collect();
        let svg = histogram(
            "h",
            "x",
            &v,
            &[("p50 = 49.5".into(), 49.5)],
            &[("limit 150".into(), 150.0)],
        )
        .unwrap_or_default();
        assert!(svg.contains("p50 = 49.5") && svg.contains("limit 150"));
    }
}
