//! A shard directory (`--runs A..B`): runs.csv, nominal.csv, study.ron, geo.json and
//! shard.json with the FNV-1a 64 checksum of each (see the [`crate::output`] docs).

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::Context;
use super::files::{create_dir, write_atomic, write_atomic_with};
use crate::error::StudyError;
use crate::provenance::Provenance;
use crate::table::{ResultTable, RowSet, write_rows_csv};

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

pub(crate) const SHARD_FORMAT: &str = "edl-study-shard-3";
/// The files of a shard that shard.json holds checksums of (`geo.json`: the study's geography,
/// [`crate::study_geo`], which the merge cannot rebuild without the study's folder).
const SHARD_FILES: [&str; 4] = ["runs.csv", "nominal.csv", "study.ron", "geo.json"];

pub(crate) fn non_finite(path: &Path, message: String) -> StudyError {
    StudyError::non_finite(Some(path.to_path_buf()), None, message)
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

pub(crate) fn write_csvs(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
) -> Result<(), StudyError> {
    let line = ctx.provenance.line();
    write_rows(&dir.join("runs.csv"), &line, table, RowSet::All)?;
    write_rows(&dir.join("nominal.csv"), &line, table, RowSet::Nominal)
}

/// Writes `rows` of `table` as a results CSV at `path` (runs.csv, nominal.csv, a grid's
/// feasible.csv), headed by the provenance `line`, streamed into the file.
pub(crate) fn write_rows(
    path: &Path,
    line: &str,
    table: &ResultTable,
    rows: RowSet<'_>,
) -> Result<(), StudyError> {
    write_atomic_with(path, &mut |w| {
        write_rows_csv(w, line, table, rows).map_err(|e| e.at(path))
    })
}
