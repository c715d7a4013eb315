//! The plots of a study (drawn with [`crate::plot`], labelled with [`crate::labels`], each
//! titled with the study's name):
//!
//! - `hist_<metric>.svg` per key metric (Monte Carlo): the distribution over all completed
//!   runs with the 5th, 50th and 95th percentiles and each limit of the metric (an `AtMost`/
//!   `AtLeast` constraint on it; for a stage's peak force its `max_force` envelope limit, the
//!   nominal run's `stages[..].envelope.max_force.limit`) as a red line whose legend gives
//!   P(exceed) — the fraction of completed runs beyond it — with its 95 % Wilson interval.
//!   A grid is not a sample of anything, so a grid gets no histograms (its heat map shows it).
//! - `scatter_<metric>.svg` per key metric: the metric against every numeric input (dispersed
//!   parameter or grid axis), the inputs ordered by |Spearman ρ| with the metric (the most
//!   influential first), at most [`SCATTER_POINTS`] completed runs: the first in index order,
//!   so the picture does not depend on sharding or thread count (a Monte Carlo's runs are
//!   independent draws, so the first 400 are a random sample of them; a grid's points are
//!   all drawn up to 400). 400 points a panel show the trend and the spread of the cloud
//!   and keep a scatter plot of 11 inputs near 150 kB (1 500 points a panel made it 1.6 MB
//!   and 10 000-run report.html 19 MB).
//! - `heat_map.svg` (grid with an objective): the objective over the two axes it is most
//!   sensitive to (|SRC|; the first two axes without a fit), the other axes held at the
//!   optimum's values (at the nominal run's without an optimum), the feasible region outlined
//!   and the optimum marked ([`crate::plot::heat_map()`]).
//! - `landing_points.svg` (Monte Carlo with landing points): at most [`LANDING_POINTS`], the
//!   first in index order, with the nominal run's landing, at equal scales.
//! - `landing_range.svg` (Monte Carlo): the landing range with its percentiles 5, 50, 95, 99.
//!
//! A plot that would show nothing — a metric whose spread (max − min) is below its
//! resolution, taken as 0.1 % of its largest magnitude (a 13 m spread of a 45.7 km landing
//! range is 0.03 %) — is left out with a note in the report, as is a plot whose axis range is
//! not finite.

use std::path::Path;

use rayon::prelude::*;

use crate::error::StudyError;
use crate::labels::with_unit;
use crate::output::{Analysis, Context, SensitivityEntry, fmt_sig, write_atomic};
pub use crate::plot::stamp;
use crate::plot::{HeatMap, Marker, file_stem, ground_plot, heat_map, histogram, scatter_panels};
use crate::spec::{Constraint, Method};
use crate::stats::{percentile_sorted, wilson_interval};
use crate::table::{ResultTable, Row};

/// Maximum number of points in each panel of a scatter plot (module docs).
pub const SCATTER_POINTS: usize = 400;
/// Maximum number of landing points in a Monte Carlo's `landing_points.svg`.
pub const LANDING_POINTS: usize = 10_000;
/// The resolution of a metric, relative to its largest magnitude (module docs).
pub const RESOLUTION: f64 = 1e-3;

/// Written plots, and notes on the plots left out.
#[derive(Debug, Default)]
pub struct Written {
    /// The file names, in the order written.
    pub plots: Vec<String>,
    /// Why a plot was left out, one line each.
    pub notes: Vec<String>,
}

impl Written {
    /// Writes the SVG, or notes why there is none (a plot that cannot be drawn is left out of
    /// the report with its reason; it does not fail the study).
    fn save(
        &mut self,
        dir: &Path,
        name: String,
        svg: Result<String, String>,
        line: &str,
    ) -> Result<(), StudyError> {
        match svg {
            Ok(svg) => {
                write_atomic(&dir.join(&name), stamp(svg, line).as_bytes())?;
                self.plots.push(name);
            }
            Err(reason) => self.notes.push(format!("plot {name} left out: {reason}")),
        }
        Ok(())
    }

    fn extend(&mut self, other: Written) {
        self.plots.extend(other.plots);
        self.notes.extend(other.notes);
    }
}

/// Whether the values spread less than their resolution (module docs).
pub fn below_resolution(values: &[f64]) -> bool {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let spread = hi - lo;
    spread.is_nan() || spread <= RESOLUTION * lo.abs().max(hi.abs())
}

/// The limits of a metric: (label, value, whether an upper limit) (module docs).
pub fn limits(ctx: &Context<'_>, table: &ResultTable, metric: &str) -> Vec<(String, f64, bool)> {
    let mut out = Vec::new();
    for c in &ctx.spec.constraints {
        match c {
            Constraint::AtMost { metric: m, value } if m == metric => {
                out.push((format!("at most {}", fmt_sig(*value)), *value, true));
            }
            Constraint::AtLeast { metric: m, value } if m == metric => {
                out.push((format!("at least {}", fmt_sig(*value)), *value, false));
            }
            _ => {}
        }
    }
    if let Some(stage) = metric.strip_suffix(".peak_force.force_N") {
        let name = format!("{stage}.envelope.max_force.limit");
        if let Some(x) = table
            .metric_index(&name)
            .and_then(|k| table.nominal().value(k))
        {
            out.push((format!("envelope limit {} N", fmt_sig(x)), x, true));
        }
    }
    out
}

/// A limit's legend: its label, then P(exceed) with its 95 % Wilson interval.
pub fn exceedance_label(label: &str, x: f64, upper: bool, values: &[f64]) -> String {
    let n = values.len();
    let k = values
        .iter()
        .filter(|&&v| if upper { v > x } else { v < x })
        .count();
    let (lo, hi) = wilson_interval(k, n);
    let p = if n > 0 { k as f64 / n as f64 } else { 0.0 };
    let what = if upper { "exceed" } else { "below" };
    format!("{label}: P({what}) = {p:.4} [{lo:.4}, {hi:.4}] ({k} of {n})")
}

/// The inputs of metric `k`'s fit, the most influential first: by the magnitude of
/// `measure` of their sensitivity rows (SRC or ρ), ties in table order.
fn inputs_by_influence(
    analysis: &Analysis,
    k: usize,
    measure: impl Fn(&SensitivityEntry) -> f64,
) -> Vec<usize> {
    let mut ranked: Vec<(usize, f64)> = analysis
        .sensitivity
        .iter()
        .filter(|e| e.0 == k)
        .map(|e| (e.1, measure(e).abs()))
        .collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    ranked.into_iter().map(|(j, _)| j).collect()
}

/// The 5th, 50th and 95th percentiles of `values` as markers.
fn percentiles(values: &[f64], unit: &str, at: &[(&str, f64)]) -> Vec<Marker> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    at.iter()
        .map(|(l, p)| {
            let x = percentile_sorted(&sorted, *p);
            (format!("{l} = {} {unit}", fmt_sig(x)), x)
        })
        .collect()
}

/// The plots of one key metric (module docs).
fn metric_plots(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
    analysis: &Analysis,
    k: usize,
    line: &str,
) -> Result<Written, StudyError> {
    let mut written = Written::default();
    let values = table.metric_values(k);
    let metric = &table.metrics[k];
    let title = ctx.spec.name.as_str();
    if values.is_empty() {
        return Ok(written);
    }
    let label = crate::labels::label(metric);
    if below_resolution(&values) {
        written.notes.push(format!(
            "plots of {} left out: its values spread less than its resolution ({} to {})",
            label.with_unit(),
            fmt_sig(values.iter().copied().fold(f64::INFINITY, f64::min)),
            fmt_sig(values.iter().copied().fold(f64::NEG_INFINITY, f64::max))
        ));
        return Ok(written);
    }
    if matches!(ctx.spec.method, Method::MonteCarlo { .. }) {
        let markers = percentiles(
            &values,
            &label.unit,
            &[("p5", 0.05), ("p50", 0.5), ("p95", 0.95)],
        );
        let limits: Vec<Marker> = limits(ctx, table, metric)
            .into_iter()
            .map(|(l, x, upper)| (exceedance_label(&l, x, upper, &values), x))
            .collect();
        written.save(
            dir,
            format!("hist_{}.svg", file_stem(metric)),
            histogram(
                &format!("{title}: {}", label.text),
                &label.with_unit(),
                &values,
                &markers,
                &limits,
            ),
            line,
        )?;
    }
    let ok: Vec<Row<'_>> = table
        .rows()
        .filter(|r| r.is_ok() && r.value(k).is_some())
        .take(SCATTER_POINTS)
        .collect();
    let y: Vec<f64> = ok.iter().filter_map(|r| r.value(k)).collect();
    // Every numeric input: those of the fit by |ρ|, then the others in table order.
    let mut chosen = inputs_by_influence(analysis, k, |&(_, _, _, rho, _)| rho);
    let rest: Vec<usize> = (0..table.parameters.len())
        .filter(|j| !table.is_text(*j) && !chosen.contains(j))
        .collect();
    chosen.extend(rest);
    if chosen.is_empty() {
        return Ok(written);
    }
    let inputs: Vec<(String, Vec<f64>)> = chosen
        .iter()
        .map(|&j| {
            (
                with_unit(&table.parameters[j]),
                ok.iter().map(|r| r.inputs[j]).collect(),
            )
        })
        .collect();
    written.save(
        dir,
        format!("scatter_{}.svg", file_stem(metric)),
        scatter_panels(
            &format!("{title}: {} against the inputs", label.text),
            &label.with_unit(),
            &inputs,
            &y,
        ),
        line,
    )?;
    Ok(written)
}

/// The grid's heat map of the objective (module docs); None without an objective or with
/// fewer than two numeric axes.
fn grid_heat_map(
    ctx: &Context<'_>,
    table: &ResultTable,
    analysis: &Analysis,
) -> Option<Result<String, String>> {
    let objective = ctx.spec.objective.as_ref()?;
    let k = table.metric_index(objective.metric())?;
    let numeric: Vec<usize> = (0..table.parameters.len())
        .filter(|&j| !table.is_text(j))
        .collect();
    if numeric.len() < 2 {
        return None;
    }
    let mut axes = inputs_by_influence(analysis, k, |&(_, _, src, _, _)| src);
    axes.truncate(2);
    for &j in &numeric {
        if axes.len() < 2 && !axes.contains(&j) {
            axes.push(j);
        }
    }
    axes.sort_unstable();
    let (ja, jb) = (axes[0], axes[1]);
    let at: Row<'_> = analysis.optimum.map_or(table.nominal(), |i| table.row(i));
    let slice: Vec<usize> = (0..table.len())
        .filter(|&i| {
            (0..table.parameters.len())
                .all(|j| j == ja || j == jb || table.row(i).inputs[j] == at.inputs[j])
        })
        .collect();
    let distinct = |j: usize| {
        let mut v: Vec<f64> = slice.iter().map(|&i| table.row(i).inputs[j]).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (xs, ys) = (distinct(ja), distinct(jb));
    let mut z = vec![None; xs.len() * ys.len()];
    let mut feasible = vec![false; xs.len() * ys.len()];
    for &i in &slice {
        let r = table.row(i);
        let (Some(ix), Some(iy)) = (
            xs.iter().position(|&x| x == r.inputs[ja]),
            ys.iter().position(|&y| y == r.inputs[jb]),
        ) else {
            continue;
        };
        let cell = iy * xs.len() + ix;
        z[cell] = if r.is_ok() { r.value(k) } else { None };
        feasible[cell] = analysis.feasible.binary_search(&i).is_ok();
    }
    let optimum = analysis.optimum.map(|i| table.row(i));
    let optimum_text = optimum
        .and_then(|r| r.value(k))
        .map(|v| format!("optimum: {}", fmt_sig(v)));
    let title = format!(
        "{}: {} over the grid",
        ctx.spec.name,
        crate::labels::label(objective.metric()).text
    );
    let others: Vec<String> = (0..table.parameters.len())
        .filter(|&j| j != ja && j != jb)
        .map(|j| {
            format!(
                "{} = {}",
                with_unit(&table.parameters[j]),
                fmt_sig(at.inputs[j])
            )
        })
        .collect();
    let subtitle = if others.is_empty() {
        String::new()
    } else {
        format!("at {}", others.join(", "))
    };
    let (xl, yl, zl) = (
        with_unit(&table.parameters[ja]),
        with_unit(&table.parameters[jb]),
        with_unit(objective.metric()),
    );
    Some(heat_map(&HeatMap {
        title: &title,
        subtitle: &subtitle,
        x_label: &xl,
        y_label: &yl,
        z_label: &zl,
        xs: &xs,
        ys: &ys,
        z: &z,
        feasible: &feasible,
        optimum: optimum
            .zip(optimum_text.as_deref())
            .map(|(r, t)| (r.inputs[ja], r.inputs[jb], t)),
    }))
}

/// Writes the study plots; returns them and notes on those left out.
pub fn write_plots(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
    key: &[usize],
    analysis: &Analysis,
) -> Result<Written, StudyError> {
    let line = ctx.provenance.line();
    let title = ctx.spec.name.as_str();
    let per_metric: Vec<Result<Written, StudyError>> = key
        .par_iter()
        .map(|&k| metric_plots(dir, ctx, table, analysis, k, &line))
        .collect();
    let mut all = Written::default();
    for r in per_metric {
        all.extend(r?);
    }
    if let Some(svg) = grid_heat_map(ctx, table, analysis) {
        all.save(dir, "heat_map.svg".to_string(), svg, &line)?;
    }
    if !matches!(ctx.spec.method, Method::MonteCarlo { .. }) {
        return Ok(all);
    }
    if let (Some(ke), Some(kn)) = (
        table.metric_index("landing.east_m"),
        table.metric_index("landing.north_m"),
    ) {
        let points: Vec<(f64, f64)> = table
            .rows()
            .filter(|r| r.is_ok())
            .filter_map(|r| Some((r.value(ke)?, r.value(kn)?)))
            .take(LANDING_POINTS)
            .collect();
        if !points.is_empty() {
            let nominal = match (table.nominal().value(ke), table.nominal().value(kn)) {
                (Some(e), Some(n)) if table.nominal().is_ok() => {
                    vec![("nominal landing".to_string(), e, n)]
                }
                _ => Vec::new(),
            };
            all.save(
                dir,
                "landing_points.svg".to_string(),
                ground_plot(&format!("{title}: landing points"), None, &points, &nominal),
                &line,
            )?;
        }
    }
    if let Some(k) = table.metric_index("landing.range_m") {
        let values = table.metric_values(k);
        if !values.is_empty() && !below_resolution(&values) {
            let markers = percentiles(
                &values,
                "m",
                &[("p5", 0.05), ("p50", 0.5), ("p95", 0.95), ("p99", 0.99)],
            );
            all.save(
                dir,
                "landing_range.svg".to_string(),
                histogram(
                    &format!("{title}: landing range"),
                    "downrange distance at landing [m]",
                    &values,
                    &markers,
                    &[],
                ),
                &line,
            )?;
        }
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution_and_exceedance() {
        // 13 m over 45.7 km is below 0.1 %; 50 m over 45.7 km is not.
        assert!(below_resolution(&[45_669.0, 45_682.0]));
        assert!(!below_resolution(&[45_650.0, 45_700.0]));
        assert!(below_resolution(&[3.0, 3.0]));
        // 2 of 10 beyond 8: p = 0.2, Wilson 95 % [0.0567, 0.5098].
        let v: Vec<f64> = (0..10).map(f64::from).collect();
        assert_eq!(
            exceedance_label("limit", 7.5, true, &v),
            "limit: P(exceed) = 0.2000 [0.0567, 0.5098] (2 of 10)"
        );
        assert_eq!(
            exceedance_label("min", 1.0, false, &v),
            "min: P(below) = 0.1000 [0.0179, 0.4042] (1 of 10)"
        );
    }
}
