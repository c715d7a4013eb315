//! Scatter panels: one metric (y, with its label) against each input (x), three panels a
//! row, in the order given (the caller orders them by sensitivity). The points are a cloud
//! of [`super::Dots`] per panel (blue, 40 % opaque, radius 2 px); non-finite pairs are not
//! drawn.

use plotters::prelude::*;

use super::{TITLE_SIZE, range_of, render_svg};

/// Scatter plots of `y` against each input, in a grid of panels; returns the SVG text.
pub fn scatter_panels(
    title: &str,
    y_label: &str,
    inputs: &[(String, Vec<f64>)],
    y: &[f64],
) -> Result<String, String> {
    let panels = inputs.len().max(1);
    let cols = panels.min(3);
    let rows = panels.div_ceil(cols);
    render_svg((400 * cols as u32, 320 * rows as u32 + 40), |root, dots| {
        let root = root.titled(title, ("sans-serif", TITLE_SIZE))?;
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
                .y_desc(y_label)
                .x_labels(5)
                .y_labels(5)
                .draw()?;
            let points = x
                .iter()
                .zip(y)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(&a, &b)| (chart.backend_coord(&(a, b)), None));
            dots.add(&area, points, 2, BLUE, 0.4)?;
        }
        Ok(())
    })
}
