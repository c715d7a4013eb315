//! Writing study outputs, shards and merging them.
//!
//! A full study directory holds:
//! - `runs.csv`: every run (see [`crate::table`]); `nominal.csv`: the nominal run, same columns;
//! - `statistics.csv`: per metric n, mean, std, min, p1, p5, p50, p95, p99, max over the
//!   completed runs;
//! - `violations.csv`: per envelope check (boolean metric) and per constraint, the number of
//!   completed runs violating it, the probability and its 95 % Wilson interval; plus the
//!   probability that a run fails at all;
//! - `sensitivity.csv`: per metric and input the SRC, the Spearman correlation and the fit's
//!   R², ranked by |SRC| within each metric;
//! - grids: `feasible.csv` (the feasible runs) and the optimum in summary.md;
//! - when the runs report a landing point: `dispersion.json`, `landing.geojson`,
//!   `landing.kml` and `landing_map.svg` ([`crate::landing`], [`crate::landing_outputs`]); the
//!   zone constraints `InRecoveryZone` and `OutsideKeepOutZones` are evaluated on the landing
//!   analysis's zone membership ([`analyse_with`]);
//! - `summary.md`: the report; SVG plots; `study.ron`: a copy of the study file.
//!
//! A shard directory (`--runs A..B`) holds `runs.csv` (its rows only), `nominal.csv`,
//! `shard.json`, `study.ron` and `geo.json` (the study's geography, [`crate::study_geo`]: the
//! merge has no study folder to load the zones and the nominal track from); [`merge`] joins shards into the full directory, byte for byte
//! what a single machine writes. Every file carries the provenance (a `#` comment line in CSV,
//! an XML comment in SVG, a section in summary.md, a key in JSON). The writers fill a staging
//! directory ([`crate::staging`]) that is moved into `--out` when complete.
//!
//! Merge trusts nothing it is given. shard.json records the FNV-1a 64 checksum of each of the
//! shard's files (runs.csv, nominal.csv, study.ron, geo.json) when written, and merge verifies them (an
//! accidental edit or a copied file is caught; a deliberate forger who also rewrites
//! shard.json is caught by the content checks where the edit breaks them). Further: every
//! shard's study.ron hashes to the study hash, and so does the `input_hash` in the header of
//! its runs.csv and nominal.csv (with the same seed); every row is in the shard's range and in
//! order, every cell parses, holds a finite number and a valid status
//! ([`crate::table::read_rows_csv`]); the shards were run with the same budget overrides; an
//! `--out` that is or lies inside an input shard is refused; and the result (provenance
//! included) does not depend on the order the shards are named in.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::StudyError;
use crate::landing::LandingAnalysis;
use crate::provenance::Provenance;
use crate::spec::{Constraint, Method, Objective, StudyFile};
use crate::stats::{self, QUANTILES};
use crate::study::RunRecord;
use crate::study_geo::StudyGeo;
use crate::table::{ResultTable, Row, num, read_rows_csv, write_rows_csv};

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StudyError> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    fs::write(&tmp, bytes).map_err(|e| StudyError::io(&tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        StudyError::io(path, e)
    })
}

/// Creates the output directory (and parents).
pub fn create_dir(dir: &Path) -> Result<(), StudyError> {
    fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))
}

/// What the writers need besides the table.
#[derive(Debug, Clone)]
pub struct Context<'a> {
    /// The parsed study file.
    pub spec: &'a StudyFile,
    /// The study file's text.
    pub text: &'a str,
    /// Provenance stamped into each file.
    pub provenance: &'a Provenance,
    /// Simulator name.
    pub simulator: &'a str,
    /// Command-line overrides of the case (`budget.max_steps=50000`), listed in the report.
    pub overrides: &'a [String],
    /// The study's geography for the landing analysis (surface, launch site, zones, nominal
    /// track; [`crate::study_geo`]); None: WGS-84, no site, no zones, no track.
    pub geo: Option<&'a StudyGeo>,
}

/// Shard metadata (shard.json).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardInfo {
    /// Format tag, `edl-study-shard-1`.
    pub format: String,
    /// Provenance of the shard.
    pub provenance: Provenance,
    /// Simulator name.
    pub simulator: String,
    /// Total number of indexed runs of the study.
    pub total_runs: usize,
    /// The run range of this shard, [start, end).
    pub range: [usize; 2],
    /// The metrics of this shard that are pass/fail checks.
    pub checks: Vec<String>,
    /// Command-line overrides of the case the runs used (`budget.max_steps=50000`, ...).
    pub overrides: Vec<String>,
    /// FNV-1a 64 checksum (16 hex digits) of each file of the shard, by file name.
    pub files: BTreeMap<String, String>,
}

const SHARD_FORMAT: &str = "edl-study-shard-3";
/// The files of a shard that shard.json holds checksums of (`geo.json`: the study's geography,
/// [`crate::study_geo`], which the merge cannot rebuild without the study's folder).
const SHARD_FILES: [&str; 4] = ["runs.csv", "nominal.csv", "study.ron", "geo.json"];

fn non_finite(path: &Path, message: String) -> StudyError {
    StudyError::NonFinite(format!("{}: {message}", path.display()))
}

fn check_names(table: &ResultTable) -> Vec<String> {
    table
        .metrics
        .iter()
        .zip(&table.checks)
        .filter(|(_, c)| **c)
        .map(|(m, _)| m.clone())
        .collect()
}

/// Writes a shard directory.
pub fn write_shard(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
    total_runs: usize,
    range: [usize; 2],
) -> Result<(), StudyError> {
    create_dir(dir)?;
    write_csvs(dir, ctx, table)?;
    write_atomic(&dir.join("study.ron"), ctx.text.as_bytes())?;
    let geo_path = dir.join("geo.json");
    let geo = crate::finite::to_string_pretty(&ctx.geo).map_err(|e| non_finite(&geo_path, e.0))?;
    write_atomic(&geo_path, geo.as_bytes())?;
    let mut files = BTreeMap::new();
    for name in SHARD_FILES {
        let path = dir.join(name);
        let bytes = fs::read(&path).map_err(|e| StudyError::io(&path, e))?;
        files.insert(name.to_string(), crate::hash::fnv1a64_hex(&bytes));
    }
    let info = ShardInfo {
        format: SHARD_FORMAT.to_string(),
        provenance: ctx.provenance.clone(),
        simulator: ctx.simulator.to_string(),
        total_runs,
        range,
        checks: check_names(table),
        overrides: ctx.overrides.to_vec(),
        files,
    };
    let path = dir.join("shard.json");
    let json = crate::finite::to_string_pretty(&info).map_err(|e| non_finite(&path, e.0))?;
    write_atomic(&path, json.as_bytes())
}

fn write_csvs(dir: &Path, ctx: &Context<'_>, table: &ResultTable) -> Result<(), StudyError> {
    let line = ctx.provenance.line();
    let rows: Vec<&Row> = table.rows.iter().collect();
    let runs = dir.join("runs.csv");
    let bytes = write_rows_csv(
        &line,
        &table.parameters,
        &table.labels,
        &table.metrics,
        &rows,
        None,
    )
    .map_err(|e| non_finite(&runs, e))?;
    write_atomic(&runs, &bytes)?;
    let nominal = dir.join("nominal.csv");
    let bytes = write_rows_csv(
        &line,
        &table.parameters,
        &table.labels,
        &table.metrics,
        &[&table.nominal],
        Some("nominal"),
    )
    .map_err(|e| non_finite(&nominal, e))?;
    write_atomic(&nominal, &bytes)
}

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
fn satisfies(row: &Row, i: usize, c: &Resolved, zones: &[crate::landing::RowZones]) -> bool {
    if !row.is_ok() {
        return false;
    }
    let z = zones.get(i).copied().unwrap_or_default();
    match c {
        Resolved::Envelopes(checks) => checks.iter().all(|&k| row.values[k] != Some(0.0)),
        Resolved::AtMost(k, value) => k.and_then(|k| row.values[k]).is_some_and(|x| x <= *value),
        Resolved::AtLeast(k, value) => k.and_then(|k| row.values[k]).is_some_and(|x| x >= *value),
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
    let ok_rows: Vec<&Row> = table.rows.iter().filter(|r| r.is_ok()).collect();
    let mut violations = Vec::new();
    for (k, name) in table.metrics.iter().enumerate() {
        if table.checks[k] {
            let present: Vec<f64> = ok_rows.iter().filter_map(|r| r.values[k]).collect();
            violations.push((
                format!("{name} is false"),
                present.iter().filter(|&&v| v == 0.0).count(),
                present.len(),
            ));
        }
    }
    let resolved: Vec<Resolved> = spec.constraints.iter().map(|c| resolve(table, c)).collect();
    for (c, r) in spec.constraints.iter().zip(&resolved) {
        let violated = (0..table.rows.len())
            .filter(|&i| table.rows[i].is_ok() && !satisfies(&table.rows[i], i, r, row_zones))
            .count();
        violations.push((format!("violates: {}", c.label()), violated, ok_rows.len()));
    }
    let failures = (table.rows.len() - ok_rows.len(), table.rows.len());
    let feasible: Vec<usize> = (0..table.rows.len())
        .filter(|&i| {
            table.rows[i].is_ok()
                && resolved
                    .iter()
                    .all(|c| satisfies(&table.rows[i], i, c, row_zones))
        })
        .collect();
    let optimum = spec.objective.as_ref().and_then(|o| {
        let k = table.metric_index(o.metric())?;
        let mut best: Option<(usize, f64)> = None;
        for &i in &feasible {
            if let Some(x) = table.rows[i].values[k] {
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
    let with_warnings = table.rows.iter().filter(|r| r.warnings > 0).count();
    let all_warnings = table.rows.iter().map(|r| r.warnings).sum();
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

fn sensitivity(table: &ResultTable) -> Vec<SensitivityEntry> {
    let ok_rows: Vec<&Row> = table.rows.iter().filter(|r| r.is_ok()).collect();
    // String parameters (a Choice of strings) have no order: they are left out of the fit.
    let numeric: Vec<usize> = (0..table.parameters.len())
        .filter(|&j| !table.is_text(j))
        .collect();
    let p = numeric.len();
    let candidates: Vec<usize> = (0..table.metrics.len())
        .filter(|&k| !table.checks[k])
        .collect();
    // Metrics present in every completed run share one fit; the others get their own.
    let (full, partial): (Vec<usize>, Vec<usize>) = candidates
        .into_iter()
        .partition(|&k| ok_rows.iter().all(|r| r.values[k].is_some()));
    let mut out = Vec::new();
    let mut fit_group = |rows: &[&Row], metrics: &[usize]| {
        if rows.len() < p + 2 || metrics.is_empty() {
            return;
        }
        if p == 0 {
            return;
        }
        let inputs: Vec<Vec<f64>> = numeric
            .iter()
            .map(|&j| rows.iter().map(|r| r.inputs[j]).collect())
            .collect();
        let outputs: Vec<Vec<f64>> = metrics
            .iter()
            .map(|&k| rows.iter().map(|r| r.values[k].unwrap_or(0.0)).collect())
            .collect();
        let Some(fit) = stats::src(&inputs, &outputs) else {
            return;
        };
        let input_ranks: Vec<Vec<f64>> = inputs.iter().map(|c| stats::ranks(c)).collect();
        let per_metric: Vec<Vec<SensitivityEntry>> = metrics
            .par_iter()
            .enumerate()
            .map(|(m, &k)| {
                if fit.coefficients[m].iter().all(|&c| c == 0.0) {
                    return Vec::new(); // constant metric
                }
                let y_ranks = stats::ranks(&outputs[m]);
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
        let rows: Vec<&Row> = ok_rows
            .iter()
            .copied()
            .filter(|r| r.values[k].is_some())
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

/// Writes the complete outputs of a study (what a single machine writes).
pub fn write_full(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
) -> Result<Analysis, StudyError> {
    create_dir(dir)?;
    // runs.csv and nominal.csv are written while the analysis runs (both deterministic).
    let (analysis, written) = rayon::join(
        || analyse_with(ctx.spec, table, ctx.geo),
        || write_csvs(dir, ctx, table),
    );
    written?;
    let line = ctx.provenance.line();

    let mut s = format!("# {line}\nmetric,n,mean,std,min,p1,p5,p50,p95,p99,max\n");
    for (k, st) in analysis.statistics.iter().enumerate() {
        if let Some(st) = st {
            let _ = write!(
                s,
                "{},{},{},{},{}",
                csv_field(&table.metrics[k]),
                st.n,
                num(st.mean),
                num(st.std),
                num(st.min)
            );
            for q in st.quantiles {
                let _ = write!(s, ",{}", num(q));
            }
            let _ = writeln!(s, ",{}", num(st.max));
        }
    }
    write_atomic(&dir.join("statistics.csv"), s.as_bytes())?;

    let mut v = format!("# {line}\nevent,count,runs,probability,ci95_low,ci95_high\n");
    let (failed, all) = analysis.failures;
    let mut push = |label: &str, k: usize, n: usize| {
        let (lo, hi) = stats::wilson_interval(k, n);
        let p = if n > 0 { k as f64 / n as f64 } else { 0.0 };
        let _ = writeln!(
            v,
            "{},{k},{n},{},{},{}",
            csv_field(label),
            num(p),
            num(lo),
            num(hi)
        );
    };
    push("run failed", failed, all);
    for (label, k, n) in &analysis.violations {
        push(label, *k, *n);
    }
    write_atomic(&dir.join("violations.csv"), v.as_bytes())?;

    let mut t = format!("# {line}\nmetric,rank,input,src,spearman,r_squared\n");
    let mut rank = 0;
    let mut last = usize::MAX;
    for &(k, j, src, rho, r2) in &analysis.sensitivity {
        rank = if k == last { rank + 1 } else { 1 };
        last = k;
        let _ = writeln!(
            t,
            "{},{rank},{},{},{},{}",
            csv_field(&table.metrics[k]),
            csv_field(&table.parameters[j]),
            num(src),
            num(rho),
            num(r2)
        );
    }
    write_atomic(&dir.join("sensitivity.csv"), t.as_bytes())?;

    if matches!(ctx.spec.method, Method::Grid { .. }) {
        let rows: Vec<&Row> = analysis.feasible.iter().map(|&i| &table.rows[i]).collect();
        let path = dir.join("feasible.csv");
        let bytes = write_rows_csv(
            &line,
            &table.parameters,
            &table.labels,
            &table.metrics,
            &rows,
            None,
        )
        .map_err(|e| non_finite(&path, e))?;
        write_atomic(&path, &bytes)?;
    }
    let mut analysis = analysis;
    let (mut plots, skipped) =
        crate::plots::write_plots(dir, ctx, table, &key_metrics(ctx.spec, table), &analysis)?;
    analysis.notes.extend(skipped);
    let (landing_files, landing_notes) = crate::landing_outputs::write(dir, ctx, table, &analysis)?;
    analysis.notes.extend(landing_notes);
    plots.extend(landing_files);
    write_atomic(
        &dir.join("summary.md"),
        report(ctx, table, &analysis, &plots).as_bytes(),
    )?;
    write_atomic(&dir.join("study.ron"), ctx.text.as_bytes())?;
    Ok(analysis)
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

pub(crate) fn fmt_sig(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e5 || x.abs() < 1e-3 {
        format!("{x:.4e}")
    } else {
        let digits = (5 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
        format!("{x:.digits$}")
    }
}

/// The landing points of a study in a few lines (None when its runs report no landing
/// point): as seen from the launch site (`launch_site_spread`), then their dispersion: the
/// mean landing point, σ east/north, the ellipses with their containment, CEP50,
/// CEP95 and the farthest landing ([`crate::dispersion::Dispersion::summary_line`]), then
/// P(outside the recovery zone) and P(in each keep-out zone) with Wilson intervals. Printed by
/// `edl study` and written into summary.md.
pub fn landing_spread(table: &ResultTable, a: &Analysis) -> Option<String> {
    let mut lines: Vec<String> = launch_site_spread(table, a).into_iter().collect();
    if let Some(l) = &a.landing {
        lines.extend(l.summary_lines());
    }
    (!lines.is_empty()).then(|| lines.join("\n"))
}

/// The landing points seen from the launch site, in one line (None without
/// `landing.north_m` and `landing.east_m`, a 3-D ParSim study): mean ± standard deviation of
/// north and east over the completed runs, and the distance from the launch site
/// (`landing.drift_m`) at p50, p95, p99 and its maximum.
fn launch_site_spread(table: &ResultTable, a: &Analysis) -> Option<String> {
    let stat = |name: &str| {
        table
            .metric_index(name)
            .and_then(|k| a.statistics.get(k).cloned().flatten())
    };
    let (north, east) = (stat("landing.north_m")?, stat("landing.east_m")?);
    let mut line = format!(
        "Landing points ({} runs): north {} ± {} m, east {} ± {} m (mean ± standard deviation)",
        north.n,
        fmt_sig(north.mean),
        fmt_sig(north.std),
        fmt_sig(east.mean),
        fmt_sig(east.std)
    );
    if let Some(d) = stat("landing.drift_m") {
        let _ = write!(
            line,
            "; distance from the launch site p50 {} m, p95 {} m, p99 {} m, max {} m",
            fmt_sig(d.quantiles[2]),
            fmt_sig(d.quantiles[3]),
            fmt_sig(d.quantiles[4]),
            fmt_sig(d.max)
        );
    }
    line.push('.');
    Some(line)
}

/// The "Landing dispersion" section of summary.md.
fn landing_section(s: &mut String, table: &ResultTable, a: &Analysis) {
    let Some(l) = &a.landing else {
        if let Some(line) = launch_site_spread(table, a) {
            let _ = writeln!(s, "\n{line}");
        }
        return;
    };
    let _ = writeln!(s, "\n## Landing dispersion\n");
    if let Some(line) = launch_site_spread(table, a) {
        let _ = writeln!(s, "{line}\n");
    }
    let Some(d) = &l.dispersion else {
        let _ = writeln!(
            s,
            "{} landing points: too few for statistics (3 needed).",
            l.points.len()
        );
        return;
    };
    let (lat, lon) = crate::dispersion::mean_degrees(d);
    let (se, sn, rho) = d.std_east_north();
    let _ = writeln!(
        s,
        "{} landing points. Mean landing point {}; in the tangent plane there: σ east {} m, \
         σ north {} m, correlation {rho:+.3}, major axis at {:.1}° from north. CEP50 {} m, CEP95 {} m (empirical, about \
         the mean); farthest landing: run {} at {} m from the mean. dispersion.json has it all; landing.geojson and \
         landing.kml map it.\n",
        d.n,
        crate::dispersion::lat_lon_text(lat, lon),
        fmt_sig(se),
        fmt_sig(sn),
        d.orientation_deg,
        fmt_sig(d.cep50_m),
        fmt_sig(d.cep95_m),
        d.farthest.0,
        fmt_sig(d.farthest.1)
    );
    let _ = writeln!(
        s,
        "| ellipse | semi-major [m] | semi-minor [m] | azimuth of major axis [deg] | normal probability | containment | 95 % CI (Wilson) |\n|---|---|---|---|---|---|---|"
    );
    for e in d.ellipses() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} | {:.4} | {:.4} | [{:.4}, {:.4}] |",
            e.label,
            fmt_sig(e.semi_major_m),
            fmt_sig(e.semi_minor_m),
            e.orientation_deg,
            e.probability,
            e.containment(),
            e.wilson.0,
            e.wilson.1
        );
    }
    let _ = writeln!(
        s,
        "\nWhere the interval of the containment misses the normal probability, the landing cloud is not normal."
    );
    if !l.zones.is_empty() {
        let _ = writeln!(
            s,
            "\n| zone event | count | landings | probability | 95 % CI (Wilson) | runs (first 20) |\n|---|---|---|---|---|---|"
        );
        for z in &l.zones {
            let runs: Vec<String> = z.runs.iter().take(20).map(|r| r.to_string()).collect();
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4} | [{:.4}, {:.4}] | {} |",
                z.label(),
                z.count,
                z.n,
                z.probability(),
                z.wilson.0,
                z.wilson.1,
                runs.join(" ")
            );
        }
    }
}

/// For each string parameter (a Choice of strings, left out of the sensitivity fit): the
/// completed runs and the mean of the key metrics (at most 4) for each of its values.
fn by_string_value(s: &mut String, table: &ResultTable, key: &[usize]) {
    let key: Vec<usize> = key.iter().copied().take(4).collect();
    for j in (0..table.parameters.len()).filter(|&j| table.is_text(j)) {
        let Some(labels) = table.labels[j].as_ref() else {
            continue;
        };
        let _ = writeln!(
            s,
            "\nBy value of `{}` (a string parameter, left out of the sensitivity fit): completed runs and mean of the key metrics.\n",
            table.parameters[j]
        );
        let names: Vec<String> = key
            .iter()
            .map(|&k| format!("`{}`", table.metrics[k]))
            .collect();
        let _ = writeln!(s, "| value | runs | {} |", names.join(" | "));
        let _ = writeln!(s, "|---|---|{}", "---|".repeat(key.len()));
        for (v, label) in labels.iter().enumerate() {
            let rows: Vec<&Row> = table
                .rows
                .iter()
                .filter(|r| r.is_ok() && r.inputs[j] == v as f64)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let means: Vec<String> = key
                .iter()
                .map(|&k| {
                    let x: Vec<f64> = rows.iter().filter_map(|r| r.values[k]).collect();
                    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
                    if x.is_empty() || !mean.is_finite() {
                        "–".to_string()
                    } else {
                        fmt_sig(mean)
                    }
                })
                .collect();
            let _ = writeln!(
                s,
                "| \"{label}\" | {} | {} |",
                rows.len(),
                means.join(" | ")
            );
        }
    }
}

/// A parameter's value for the report: its string, or the number.
fn input_text(table: &ResultTable, j: usize, x: f64) -> String {
    match table.label(j, x) {
        Some(text) => format!("\"{text}\""),
        None => fmt_sig(x),
    }
}

fn inputs_text(table: &ResultTable, row: &Row) -> String {
    table
        .parameters
        .iter()
        .zip(&row.inputs)
        .enumerate()
        .map(|(j, (p, x))| format!("`{p}` = {}", input_text(table, j, *x)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn report(ctx: &Context<'_>, table: &ResultTable, a: &Analysis, plots: &[String]) -> String {
    let spec = ctx.spec;
    let p = ctx.provenance;
    let mut s = String::new();
    let title = if spec.name.is_empty() {
        "edl study"
    } else {
        &spec.name
    };
    let _ = writeln!(s, "# {title}\n");
    let _ = writeln!(s, "| provenance | |\n|---|---|");
    let _ = writeln!(
        s,
        "| edl version | {} |\n| git revision | {} |",
        p.edl_version, p.git_revision
    );
    let _ = writeln!(
        s,
        "| seed | {} |\n| study file hash (FNV-1a 64) | {} |\n| simulator | {} |\n",
        p.seed, p.input_hash, ctx.simulator
    );
    let (failed, all) = a.failures;
    let method = match &spec.method {
        Method::Grid { .. } => format!("full-factorial grid of {all} points"),
        Method::MonteCarlo { runs, seed, .. } => format!("Monte Carlo, {runs} runs, seed {seed}"),
    };
    let _ = writeln!(
        s,
        "Method: {method}. Completed runs: {} of {all}; failed: {failed}.\n",
        all - failed
    );
    let (with_warnings, warnings) = a.warnings;
    let _ = writeln!(
        s,
        "Runs with warnings: {with_warnings} of {all} ({warnings} warnings in all; the `warnings` column of \
         runs.csv counts them per run; the nominal run has {}).\n",
        table.nominal.warnings
    );
    if !ctx.overrides.is_empty() {
        let _ = writeln!(
            s,
            "Case overrides from the command line, in every run: {}.\n",
            ctx.overrides
                .iter()
                .map(|o| format!("`{o}`"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(s, "## Parameters\n\n| parameter | nominal |\n|---|---|");
    for (j, (name, x)) in table
        .parameters
        .iter()
        .zip(&table.nominal.inputs)
        .enumerate()
    {
        let _ = writeln!(s, "| `{name}` | {} |", input_text(table, j, *x));
    }
    let _ = writeln!(s, "\n## Nominal run\n");
    if table.nominal.is_ok() {
        let _ = writeln!(s, "| metric | value |\n|---|---|");
        for k in key_metrics(spec, table) {
            if let Some(x) = table.nominal.values[k] {
                let _ = writeln!(s, "| `{}` | {} |", table.metrics[k], fmt_sig(x));
            }
        }
    } else {
        let _ = writeln!(
            s,
            "The nominal run {}: {}",
            table.nominal.status, table.nominal.error
        );
    }
    let _ = writeln!(s, "\n## Statistics over the completed runs\n");
    let _ = writeln!(
        s,
        "| metric | n | mean | std | min | p1 | p5 | p50 | p95 | p99 | max |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    let mut constant = 0;
    for (k, st) in a.statistics.iter().enumerate() {
        if let Some(st) = st {
            if st.min == st.max {
                constant += 1;
                continue;
            }
            let q: Vec<String> = st.quantiles.iter().map(|&x| fmt_sig(x)).collect();
            let _ = writeln!(
                s,
                "| `{}` | {} | {} | {} | {} | {} | {} |",
                table.metrics[k],
                st.n,
                fmt_sig(st.mean),
                fmt_sig(st.std),
                fmt_sig(st.min),
                q.join(" | "),
                fmt_sig(st.max)
            );
        }
    }
    let _ = writeln!(
        s,
        "\nQuantiles: {} (type 7, linear between order statistics). {constant} metrics that are the same in every run \
         are left out here; statistics.csv has them all.",
        QUANTILES.map(|q| q.0).join(", ")
    );
    by_string_value(&mut s, table, &key_metrics(spec, table));
    landing_section(&mut s, table, a);
    let _ = writeln!(s, "\n## Envelope checks and constraints\n");
    let _ = writeln!(
        s,
        "| event | count | runs | probability | 95 % CI (Wilson) |\n|---|---|---|---|---|"
    );
    let mut events = vec![("run failed".to_string(), failed, all)];
    events.extend(a.violations.iter().cloned());
    for (label, k, n) in events {
        let (lo, hi) = stats::wilson_interval(k, n);
        let prob = if n > 0 { k as f64 / n as f64 } else { 0.0 };
        let _ = writeln!(
            s,
            "| {label} | {k} | {n} | {:.4} | [{:.4}, {:.4}] |",
            prob, lo, hi
        );
    }
    if matches!(spec.method, Method::Grid { .. }) {
        let _ = writeln!(s, "\n## Feasible set and optimum\n");
        let _ = writeln!(
            s,
            "{} of {all} grid points satisfy every constraint (feasible.csv).\n",
            a.feasible.len()
        );
        match (&spec.objective, a.optimum) {
            (Some(o), Some(i)) => {
                let row = &table.rows[i];
                let (verb, m) = match o {
                    Objective::Minimize(m) => ("minimising", m),
                    Objective::Maximize(m) => ("maximising", m),
                };
                let k = table.metric_index(m).unwrap_or(0);
                let _ = writeln!(
                    s,
                    "Optimum ({verb} `{m}`): run {}: {}; `{m}` = {}.\n",
                    row.index,
                    inputs_text(table, row),
                    row.values[k].map_or("-".into(), fmt_sig)
                );
                let _ = writeln!(s, "| metric | value |\n|---|---|");
                for k in key_metrics(spec, table) {
                    if let Some(x) = row.values[k] {
                        let _ = writeln!(s, "| `{}` | {} |", table.metrics[k], fmt_sig(x));
                    }
                }
            }
            (Some(o), None) => {
                let _ = writeln!(
                    s,
                    "No feasible point has `{}`: there is no optimum.",
                    o.metric()
                );
            }
            (None, _) => {
                let _ = writeln!(s, "No objective was given.");
            }
        }
    }
    let _ = writeln!(s, "\n## Sensitivity\n");
    let _ = writeln!(
        s,
        "Standardised regression coefficients (SRC, least squares on standardised inputs and output; R² tells how \
         much of the variance the linear model explains) and Spearman rank correlations, ranked by |SRC|. All metrics \
         are in sensitivity.csv.\n"
    );
    for k in key_metrics(spec, table) {
        let entries: Vec<_> = a.sensitivity.iter().filter(|e| e.0 == k).collect();
        if entries.is_empty() {
            continue;
        }
        let _ = writeln!(
            s,
            "### `{}` (R² = {:.3})\n\n| input | SRC | Spearman |\n|---|---|---|",
            table.metrics[k], entries[0].4
        );
        for e in entries {
            let _ = writeln!(
                s,
                "| `{}` | {:+.3} | {:+.3} |",
                table.parameters[e.1], e.2, e.3
            );
        }
        let _ = writeln!(s);
    }
    let failed_rows: Vec<&Row> = table.rows.iter().filter(|r| !r.is_ok()).collect();
    if !failed_rows.is_empty() {
        let _ = writeln!(
            s,
            "## Failed runs (first 20 of {}; all in runs.csv)\n",
            failed_rows.len()
        );
        for r in failed_rows.iter().take(20) {
            let _ = writeln!(
                s,
                "- run {} ({}): {}; {}",
                r.index,
                r.status,
                inputs_text(table, r),
                r.error.replace('\n', " ")
            );
        }
        let _ = writeln!(s);
    }
    if !a.notes.is_empty() {
        let _ = writeln!(s, "## Left out\n");
        for n in &a.notes {
            let _ = writeln!(s, "- {n}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Plots\n");
    for p in plots {
        let _ = writeln!(s, "- [{p}]({p})");
    }
    s
}

fn read(path: &Path) -> Result<String, StudyError> {
    fs::read_to_string(path).map_err(|e| StudyError::read(path, e))
}

/// The absolute, symlink-free form of `path`, also for a path that does not exist yet (its
/// longest existing ancestor resolved, the rest appended).
fn resolved(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut rest = Vec::new();
    let mut at = absolute.as_path();
    loop {
        if let Ok(real) = fs::canonicalize(at) {
            return rest.iter().rev().fold(real, |p, name| p.join(name));
        }
        match (at.parent(), at.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                at = parent;
            }
            _ => return absolute,
        }
    }
}

/// Verifies a shard's file against the checksum recorded in its shard.json.
fn verify_checksum(dir: &Path, info: &ShardInfo, name: &str) -> Result<Vec<u8>, StudyError> {
    let path = dir.join(name);
    let bytes = fs::read(&path).map_err(|e| StudyError::read(&path, e))?;
    let recorded = info.files.get(name).ok_or_else(|| {
        StudyError::Merge(format!(
            "{}: shard.json records no checksum of {name}",
            dir.display()
        ))
    })?;
    let actual = crate::hash::fnv1a64_hex(&bytes);
    if *recorded != actual {
        return Err(StudyError::Merge(format!(
            "{}: {name} has checksum {actual}, but shard.json recorded {recorded} when the shard \
             was written: the file was changed or replaced",
            path.display()
        )));
    }
    Ok(bytes)
}

/// Checks the `input_hash` and `seed` in the first line of a shard's CSV file.
fn verify_csv_provenance(path: &Path, bytes: &[u8], p: &Provenance) -> Result<(), StudyError> {
    let text = String::from_utf8_lossy(bytes);
    let pairs = crate::table::provenance_pairs(&text);
    let get = |key: &str| {
        pairs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    };
    let seed = p.seed.to_string();
    match (get("input_hash"), get("seed")) {
        (Some(h), Some(s)) if h == p.input_hash && s == seed => Ok(()),
        (h, s) => Err(StudyError::Merge(format!(
            "{}: its header says input_hash={} seed={}, but the study has input_hash={} seed={}: \
             the file comes from another study",
            path.display(),
            h.unwrap_or("(none)"),
            s.unwrap_or("(none)"),
            p.input_hash,
            seed
        ))),
    }
}

/// Keeps the first shard's `this` in `seen`; a later shard's must equal it (`what` names it
/// in the error, with the shard `dir` and the first shard `first`).
fn same_in_every_shard<T: PartialEq>(
    seen: &mut Option<T>,
    this: T,
    dir: &Path,
    first: &Path,
    what: &str,
) -> Result<(), StudyError> {
    match seen {
        None => *seen = Some(this),
        Some(s) if *s == this => {}
        Some(_) => {
            return Err(StudyError::Merge(format!(
                "{}: {what} differs from that of {}",
                dir.display(),
                first.display()
            )));
        }
    }
    Ok(())
}

/// Merges shard directories into `out`, writing exactly what one machine would have written.
/// The shards must come from the same study file (same hash), cover `0..total` without
/// overlap, agree on the nominal run and pass every content check of the module docs. The
/// result does not depend on the order the shards are named in.
pub fn merge(shards: &[PathBuf], out: &Path) -> Result<Analysis, StudyError> {
    if shards.is_empty() {
        return Err(StudyError::Merge("no shard directories given".into()));
    }
    let out_real = resolved(out);
    let mut infos = Vec::new();
    for dir in shards {
        let real = resolved(dir);
        if out_real == real || out_real.starts_with(&real) {
            return Err(StudyError::Merge(format!(
                "--out {} is or lies inside the input shard {}: merging would overwrite it",
                out.display(),
                dir.display()
            )));
        }
        let path = dir.join("shard.json");
        let info: ShardInfo = serde_json::from_str(&read(&path)?).map_err(|e| {
            StudyError::Merge(format!("{}: not a shard description: {e}", path.display()))
        })?;
        if info.format != SHARD_FORMAT {
            return Err(StudyError::Merge(format!(
                "{}: unknown format `{}` (expected `{SHARD_FORMAT}`: rerun the shard with this edl)",
                path.display(),
                info.format
            )));
        }
        infos.push((dir.clone(), info));
    }
    // Range order, whatever the order on the command line: everything taken from "the first"
    // shard (provenance, error wording) is then the same for any naming order.
    infos.sort_by(|a, b| a.1.range.cmp(&b.1.range).then_with(|| a.0.cmp(&b.0)));
    let first = infos[0].1.clone();
    for (dir, info) in &infos {
        if info.provenance.input_hash != first.provenance.input_hash
            || info.provenance.seed != first.provenance.seed
            || info.total_runs != first.total_runs
        {
            return Err(StudyError::Merge(format!(
                "{} comes from another study (hash {}, seed {}, {} runs) than {} (hash {}, seed {}, {} runs)",
                dir.display(),
                info.provenance.input_hash,
                info.provenance.seed,
                info.total_runs,
                infos[0].0.display(),
                first.provenance.input_hash,
                first.provenance.seed,
                first.total_runs
            )));
        }
        if info.overrides != first.overrides || info.simulator != first.simulator {
            return Err(StudyError::Merge(format!(
                "{} was run with other settings ({}, overrides [{}]) than {} ({}, overrides [{}])",
                dir.display(),
                info.simulator,
                info.overrides.join(", "),
                infos[0].0.display(),
                first.simulator,
                first.overrides.join(", ")
            )));
        }
    }
    let mut next = 0;
    for (dir, info) in &infos {
        if info.range[0] != next || info.range[1] <= info.range[0] {
            let what = if info.range[1] <= info.range[0] {
                "is empty"
            } else if info.range[0] < next {
                "overlaps the previous shard"
            } else {
                "leaves a gap before it"
            };
            return Err(StudyError::Merge(format!(
                "{} (runs {}..{}) {what}: runs {}..{} expected next",
                dir.display(),
                info.range[0],
                info.range[1],
                next,
                info.range[0].max(next)
            )));
        }
        next = info.range[1];
    }
    if next != first.total_runs {
        return Err(StudyError::Merge(format!(
            "runs {next}..{} are in no shard",
            first.total_runs
        )));
    }
    let mut text = String::new();
    for (k, (dir, info)) in infos.iter().enumerate() {
        let bytes = verify_checksum(dir, info, "study.ron")?;
        if crate::hash::fnv1a64_hex(&bytes) != first.provenance.input_hash {
            return Err(StudyError::Merge(format!(
                "{}: study.ron does not match the study hash {}",
                dir.display(),
                first.provenance.input_hash
            )));
        }
        if k == 0 {
            text = String::from_utf8(bytes).map_err(|_| {
                StudyError::Merge(format!("{}: study.ron is not UTF-8", dir.display()))
            })?;
        }
    }
    let spec = crate::load::parse_study_text(&text, "study.ron")?;
    let (parameters, mut labels): (Vec<String>, Vec<Option<Vec<String>>>) = match &spec.method {
        Method::Grid { axes } => axes.iter().map(|a| (a.parameter.clone(), None)).collect(),
        Method::MonteCarlo { dispersions, .. } => dispersions
            .iter()
            .map(|d| {
                let texts = match &d.distribution {
                    crate::dist::Distribution::Choice { values }
                        if d.distribution.is_text_choice() =>
                    {
                        values
                            .iter()
                            .map(|v| v.as_text().map(str::to_string))
                            .collect::<Option<Vec<String>>>()
                    }
                    _ => None,
                };
                (d.parameter.clone(), texts)
            })
            .collect(),
    };
    let mut checks: Vec<String> = infos
        .iter()
        .flat_map(|(_, i)| i.checks.iter().cloned())
        .collect();
    checks.sort();
    checks.dedup();
    let mut nominal = None;
    let mut records = Vec::new();
    for (dir, info) in &infos {
        for name in ["nominal.csv", "runs.csv"] {
            let bytes = verify_checksum(dir, info, name)?;
            verify_csv_provenance(&dir.join(name), &bytes, &first.provenance)?;
        }
        let nom = read_rows_csv(
            &dir.join("nominal.csv"),
            &parameters,
            &mut labels,
            true,
            &checks,
        )?;
        let nom = match <[RunRecord; 1]>::try_from(nom) {
            Ok([n]) => n,
            Err(v) => {
                return Err(StudyError::Merge(format!(
                    "{}: nominal.csv holds {} rows, expected 1",
                    dir.display(),
                    v.len()
                )));
            }
        };
        same_in_every_shard(&mut nominal, nom, dir, &infos[0].0, "the nominal run")?;
        let rows = read_rows_csv(
            &dir.join("runs.csv"),
            &parameters,
            &mut labels,
            false,
            &checks,
        )?;
        let expected = info.range[1] - info.range[0];
        if let Some((k, r)) = rows
            .iter()
            .enumerate()
            .find(|(k, r)| r.index != info.range[0] + k)
        {
            return Err(StudyError::Merge(format!(
                "{}: runs.csv row {} holds run {}, expected run {} (the shard holds runs {}..{} in order)",
                dir.display(),
                k + 1,
                r.index,
                info.range[0] + k,
                info.range[0],
                info.range[1]
            )));
        }
        if rows.len() != expected {
            return Err(StudyError::Merge(format!(
                "{}: runs.csv holds {} runs, expected {expected} (runs {}..{})",
                dir.display(),
                rows.len(),
                info.range[0],
                info.range[1]
            )));
        }
        records.extend(rows);
    }
    let nominal = nominal.ok_or_else(|| StudyError::Merge("no nominal run".into()))?;
    let table = ResultTable::build(parameters, &nominal, &records).with_labels(labels);
    // The study's geography (zones, launch site, nominal track): the same in every shard.
    let mut geo: Option<Option<StudyGeo>> = None;
    for (dir, info) in &infos {
        let bytes = verify_checksum(dir, info, "geo.json")?;
        let this: Option<StudyGeo> = serde_json::from_slice(&bytes).map_err(|e| {
            StudyError::Merge(format!(
                "{}: geo.json is not a study geography: {e}",
                dir.display()
            ))
        })?;
        same_in_every_shard(&mut geo, this, dir, &infos[0].0, "geo.json")?;
    }
    let geo = geo.flatten();
    let ctx = Context {
        spec: &spec,
        text: &text,
        provenance: &first.provenance,
        simulator: &first.simulator,
        overrides: &first.overrides,
        geo: geo.as_ref(),
    };
    let staging = crate::staging::Staging::begin(out)?;
    let analysis = write_full(staging.dir(), &ctx, &table)?;
    staging.commit()?;
    Ok(analysis)
}
