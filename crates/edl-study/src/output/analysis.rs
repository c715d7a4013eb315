//! The analysis of a result table: statistics per metric, envelope-check and constraint
//! violations with their counts, the feasible set and optimum of a grid, the sensitivity
//! (standardised regression coefficients of a linear least-squares fit on standardised inputs
//! and output, with its R², and Spearman rank correlations; Saltelli et al., *Global
//! Sensitivity Analysis: The Primer*, 2008, §1.2.5), and the landing analysis.

use rayon::prelude::*;

use crate::landing::LandingAnalysis;
use crate::spec::{Constraint, Objective, StudyFile};
use crate::stats;
use crate::study_geo::StudyGeo;
use std::borrow::Cow;

use crate::table::{ResultTable, Row, is_absent};

/// One sensitivity result: (metric column, input column, SRC, Spearman ρ, R² of the fit).
pub type SensitivityEntry = (usize, usize, f64, f64, f64);

/// Everything computed from a table for the report.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Statistics per metric (None when no run has the metric).
    pub statistics: Vec<Option<stats::Summary>>,
    /// (label, violations, completed runs) for each check and constraint.
    pub violations: Vec<(String, usize, usize)>,
    /// Failed (not ok) runs and all runs.
    pub failures: (usize, usize),
    /// Feasible run positions in `rows` (grid) — every constraint satisfied.
    pub feasible: Vec<usize>,
    /// The best feasible run position (grid with an objective).
    pub optimum: Option<usize>,
    /// (metric, input, src, spearman, r²), ranked within each metric by |src|.
    pub sensitivity: Vec<SensitivityEntry>,
    /// Runs with at least one warning, and the warnings of all runs together.
    pub warnings: (usize, usize),
    /// What was left out and why (statistics or a fit that would not be finite, a plot whose
    /// axis range is not finite), for the report.
    pub notes: Vec<String>,
    /// The landing analysis (None when the runs report no landing point; [`crate::landing`]).
    pub landing: Option<LandingAnalysis>,
}

/// A constraint with its metric resolved to a column.
enum Resolved {
    Envelopes(Vec<usize>),
    AtMost(Option<usize>, f64),
    AtLeast(Option<usize>, f64),
    InRecoveryZone,
    OutsideKeepOutZones,
}

fn resolve(table: &ResultTable, c: &Constraint) -> Resolved {
    match c {
        Constraint::Envelopes => Resolved::Envelopes(
            (0..table.metrics.len())
                .filter(|&k| table.checks[k])
                .collect(),
        ),
        Constraint::AtMost { metric, value } => {
            Resolved::AtMost(table.metric_index(metric), *value)
        }
        Constraint::AtLeast { metric, value } => {
            Resolved::AtLeast(table.metric_index(metric), *value)
        }
        Constraint::InRecoveryZone => Resolved::InRecoveryZone,
        Constraint::OutsideKeepOutZones => Resolved::OutsideKeepOutZones,
    }
}

/// Whether row `i` of the table satisfies a constraint; `zones` is the landing analysis's
/// zone membership by row (a run without a landing point violates a zone constraint).
fn satisfies(row: Row<'_>, i: usize, c: &Resolved, zones: &[crate::landing::RowZones]) -> bool {
    if !row.is_ok() {
        return false;
    }
    let z = zones.get(i).copied().unwrap_or_default();
    match c {
        Resolved::Envelopes(checks) => checks.iter().all(|&k| row.value(k) != Some(0.0)),
        Resolved::AtMost(k, value) => k.and_then(|k| row.value(k)).is_some_and(|x| x <= *value),
        Resolved::AtLeast(k, value) => k.and_then(|k| row.value(k)).is_some_and(|x| x >= *value),
        Resolved::InRecoveryZone => z.landed && z.in_recovery,
        Resolved::OutsideKeepOutZones => z.landed && !z.in_keep_out,
    }
}

/// Computes statistics, violations, feasibility, optimum and sensitivity (no zones: the
/// study's geography is the default one, see [`analyse_with`]).
pub fn analyse(spec: &StudyFile, table: &ResultTable) -> Analysis {
    analyse_with(spec, table, None)
}

/// Computes statistics, violations, feasibility, optimum, sensitivity and the landing
/// analysis with the study's geography (zones for the zone constraints).
pub fn analyse_with(spec: &StudyFile, table: &ResultTable, geo: Option<&StudyGeo>) -> Analysis {
    let default_geo = StudyGeo::default();
    let landing = LandingAnalysis::compute(
        table,
        geo.unwrap_or(&default_geo),
        &crate::landing::probabilities(spec),
    );
    let row_zones: &[crate::landing::RowZones] =
        landing.as_ref().map_or(&[], |l| l.row_zones.as_slice());
    let mut notes = Vec::new();
    let statistics: Vec<Option<stats::Summary>> = (0..table.metrics.len())
        .into_par_iter()
        .map(|k| stats::summarize(&table.metric_values(k)))
        .collect();
    // The values are finite; their sums need not be (values near 1e308). Such statistics are
    // left out, with a note, rather than written as inf.
    let statistics = statistics
        .into_iter()
        .enumerate()
        .map(|(k, st)| match st {
            Some(st) if !st.is_finite() => {
                notes.push(format!(
                    "statistics of `{}` left out: they are not finite (values from {} to {})",
                    table.metrics[k],
                    edl_core::limits::format_number(st.min),
                    edl_core::limits::format_number(st.max)
                ));
                None
            }
            other => other,
        })
        .collect();
    let ok_rows = ok_positions(table);
    let mut violations = Vec::new();
    for (k, name) in table.metrics.iter().enumerate() {
        if table.checks[k] {
            let column = table.column(k);
            let present = ok_rows.iter().filter(|&&i| !is_absent(column[i]));
            let (mut count, mut false_count) = (0, 0);
            for &i in present {
                count += 1;
                false_count += usize::from(column[i] == 0.0);
            }
            violations.push((format!("{name} is false"), false_count, count));
        }
    }
    let resolved: Vec<Resolved> = spec.constraints.iter().map(|c| resolve(table, c)).collect();
    for (c, r) in spec.constraints.iter().zip(&resolved) {
        let violated = ok_rows
            .iter()
            .filter(|&&i| !satisfies(table.row(i), i, r, row_zones))
            .count();
        violations.push((format!("violates: {}", c.label()), violated, ok_rows.len()));
    }
    let failures = (table.len() - ok_rows.len(), table.len());
    let feasible: Vec<usize> = ok_rows
        .iter()
        .copied()
        .filter(|&i| {
            resolved
                .iter()
                .all(|c| satisfies(table.row(i), i, c, row_zones))
        })
        .collect();
    let optimum = spec.objective.as_ref().and_then(|o| {
        let k = table.metric_index(o.metric())?;
        let mut best: Option<(usize, f64)> = None;
        for &i in &feasible {
            if let Some(x) = table.row(i).value(k) {
                let better = match (o, best) {
                    (_, None) => true,
                    (Objective::Minimize(_), Some((_, b))) => x < b,
                    (Objective::Maximize(_), Some((_, b))) => x > b,
                };
                if better {
                    best = Some((i, x));
                }
            }
        }
        best.map(|(i, _)| i)
    });
    let mut sensitivity = sensitivity(table);
    let mut dropped: Vec<usize> = sensitivity
        .iter()
        .filter(|e| !(e.2.is_finite() && e.3.is_finite() && e.4.is_finite()))
        .map(|e| e.0)
        .collect();
    dropped.dedup();
    for &k in &dropped {
        notes.push(format!(
            "sensitivity of `{}` left out: the fit is not finite",
            table.metrics[k]
        ));
    }
    sensitivity.retain(|e| !dropped.contains(&e.0));
    let with_warnings = table.rows().filter(|r| r.warnings > 0).count();
    let all_warnings = table.rows().map(|r| r.warnings).sum();
    Analysis {
        statistics,
        violations,
        failures,
        feasible,
        optimum,
        sensitivity,
        warnings: (with_warnings, all_warnings),
        notes,
        landing,
    }
}

/// The positions of the completed runs.
fn ok_positions(table: &ResultTable) -> Vec<usize> {
    (0..table.len()).filter(|&i| table.row(i).is_ok()).collect()
}

fn sensitivity(table: &ResultTable) -> Vec<SensitivityEntry> {
    let ok_rows = ok_positions(table);
    // String parameters (a Choice of strings) have no order: they are left out of the fit.
    let numeric: Vec<usize> = (0..table.parameters.len())
        .filter(|&j| !table.is_text(j))
        .collect();
    let p = numeric.len();
    let candidates: Vec<usize> = (0..table.metrics.len())
        .filter(|&k| !table.checks[k])
        .collect();
    // Metrics present in every completed run share one fit; the others get their own.
    let (full, partial): (Vec<usize>, Vec<usize>) = candidates.into_iter().partition(|&k| {
        let column = table.column(k);
        ok_rows.iter().all(|&i| !is_absent(column[i]))
    });
    let mut out = Vec::new();
    // `rows`: positions of runs that all have every metric of `metrics`.
    let mut fit_group = |rows: &[usize], metrics: &[usize]| {
        if rows.len() < p + 2 || metrics.is_empty() {
            return;
        }
        if p == 0 {
            return;
        }
        // The inputs of the fit, gathered when the fit asks for them (the design matrix is
        // built twice) and for the ranks after it, rather than held through the SVD.
        let input =
            |j: usize| -> Vec<f64> { rows.iter().map(|&i| table.row(i).inputs[j]).collect() };
        // Over every run, a metric's values are its column: borrowed from memory (or read
        // from the scratch file of a large table), never copied.
        let every_run = rows.len() == table.len();
        let output = |m: usize| -> Cow<'_, [f64]> {
            let column = table.column(metrics[m]);
            if every_run {
                column
            } else {
                Cow::Owned(rows.iter().map(|&i| column[i]).collect())
            }
        };
        let fit_input = |j: usize| Cow::Owned(input(numeric[j]));
        let Some(fit) = stats::src_with(p, &fit_input, metrics.len(), &output) else {
            return;
        };
        let input_ranks: Vec<Vec<f64>> = numeric.iter().map(|&j| stats::ranks(&input(j))).collect();
        let per_metric: Vec<Vec<SensitivityEntry>> = metrics
            .par_iter()
            .enumerate()
            .map(|(m, &k)| {
                if fit.coefficients[m].iter().all(|&c| c == 0.0) {
                    return Vec::new(); // constant metric
                }
                let y_ranks = stats::ranks(&output(m));
                let mut entries: Vec<SensitivityEntry> = (0..p)
                    .map(|j| {
                        (
                            k,
                            numeric[j],
                            fit.coefficients[m][j],
                            stats::pearson(&input_ranks[j], &y_ranks),
                            fit.r_squared[m],
                        )
                    })
                    .collect();
                entries.sort_by(|a, b| b.2.abs().total_cmp(&a.2.abs()).then(a.1.cmp(&b.1)));
                entries
            })
            .collect();
        out.extend(per_metric.into_iter().flatten());
    };
    fit_group(&ok_rows, &full);
    for k in partial {
        let column = table.column(k);
        let rows: Vec<usize> = ok_rows
            .iter()
            .copied()
            .filter(|&i| !is_absent(column[i]))
            .collect();
        fit_group(&rows, &[k]);
    }
    out.sort_by_key(|e| e.0);
    out
}

/// The metrics to plot: the study's `key_metrics`, or a default set found in the table.
pub fn key_metrics(spec: &StudyFile, table: &ResultTable) -> Vec<usize> {
    if !spec.key_metrics.is_empty() {
        return spec
            .key_metrics
            .iter()
            .filter_map(|m| table.metric_index(m))
            .collect();
    }
    const PREFERRED: [&str; 12] = [
        "landing.speed_m_s",
        "landing.range_m",
        "landing.drift_m",
        "landing.time_s",
        "max_speed.speed_m_s",
        "max_speed_m_s",
        "max_mach",
        "max_dynamic_pressure_Pa",
        "max_dynamic_pressure_pa",
        "max_heat_flux_W_m2",
        "max_alpha_total_deg",
        "end.speed_m_s",
    ];
    let mut out: Vec<usize> = PREFERRED
        .iter()
        .filter_map(|m| table.metric_index(m))
        .collect();
    for (k, m) in table.metrics.iter().enumerate() {
        if m.ends_with("peak_force.force_N") && !out.contains(&k) {
            out.push(k);
        }
    }
    if out.is_empty() {
        out = (0..table.metrics.len())
            .filter(|&k| !table.checks[k])
            .take(6)
            .collect();
    }
    if let Some(o) = &spec.objective {
        if let Some(k) = table.metric_index(o.metric()) {
            if !out.contains(&k) {
                out.insert(0, k);
            }
        }
    }
    out
}
