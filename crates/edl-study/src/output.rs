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
//! merge has no study folder to load the zones and the nominal track from); [`merge()`] joins shards into the full directory, byte for byte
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
//!
//! One concept per file: [`files`](mod@files) (atomic writes), [`format`](mod@format) (CSV fields and numbers in
//! text), [`shard`] (a shard directory), [`analysis`] (statistics, violations, feasibility,
//! sensitivity), [`full`] (the complete outputs), [`report_md`] (summary.md), [`merge`](mod@merge).

pub mod analysis;
pub mod files;
pub mod format;
pub mod full;
pub mod merge;
pub mod report_md;
pub mod shard;

pub use analysis::{Analysis, SensitivityEntry, analyse, analyse_with, key_metrics};
pub use files::{create_dir, write_atomic};
pub(crate) use format::fmt_sig;
pub use full::write_full;
pub use merge::merge;
pub use report_md::landing_spread;
pub use shard::{ShardInfo, write_shard};

use crate::provenance::Provenance;
use crate::spec::StudyFile;
use crate::study_geo::StudyGeo;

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
