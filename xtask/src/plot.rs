//! The validation report's figures: edl-study's stacked panels
//! ([`edl_study::plot::panels`]), with plotters' errors as `anyhow` errors for xtask.

use anyhow::{Result, anyhow};

pub use edl_study::plot::panels::{Panel, Series, thin};

/// Renders panels stacked vertically into one SVG document
/// ([`edl_study::plot::panels::render`]).
pub fn render(panels: &[Panel], width: u32, panel_height: u32) -> Result<String> {
    edl_study::plot::panels::render(panels, width, panel_height).map_err(|e| anyhow!(e))
}
