//! Merging shard directories into the full study directory (the checks are in the
//! [`crate::output`] docs).

use std::fs;
use std::path::{Path, PathBuf};

use super::Context;
use super::analysis::Analysis;
use super::full::write_full;
use super::shard::{SHARD_FORMAT, ShardInfo};
use crate::error::StudyError;
use crate::merge_error::{MergeError, RangeProblem};
use crate::provenance::Provenance;
use crate::spec::Method;
use crate::study::RunRecord;
use crate::study_geo::StudyGeo;
use crate::table::{Schema, TableBuilder, read_rows_csv};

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
    let recorded = info.files.get(name).ok_or_else(|| MergeError::NoChecksum {
        dir: dir.to_path_buf(),
        file: name.to_string(),
    })?;
    let actual = crate::hash::fnv1a64_hex(&bytes);
    if *recorded != actual {
        return Err(MergeError::Checksum {
            path,
            file: name.to_string(),
            actual,
            recorded: recorded.clone(),
        }
        .into());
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
        (h, s) => Err(MergeError::CsvProvenance {
            path: path.to_path_buf(),
            found_hash: h.map(str::to_string),
            found_seed: s.map(str::to_string),
            input_hash: p.input_hash.clone(),
            seed: p.seed,
        }
        .into()),
    }
}

/// Keeps the first shard's `this` in `seen`; a later shard's must equal it (`what` names it
/// in the error, with the shard `dir` and the first shard `first`).
fn same_in_every_shard<T: PartialEq>(
    seen: &mut Option<T>,
    this: T,
    dir: &Path,
    first: &Path,
    what: &'static str,
) -> Result<(), StudyError> {
    match seen {
        None => *seen = Some(this),
        Some(s) if *s == this => {}
        Some(_) => {
            return Err(MergeError::Differs {
                dir: dir.to_path_buf(),
                what,
                first: first.to_path_buf(),
            }
            .into());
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
        return Err(MergeError::NoShards.into());
    }
    let out_real = resolved(out);
    let mut infos = Vec::new();
    for dir in shards {
        let real = resolved(dir);
        if out_real == real || out_real.starts_with(&real) {
            return Err(MergeError::OutInsideShard {
                out: out.to_path_buf(),
                shard: dir.clone(),
            }
            .into());
        }
        let path = dir.join("shard.json");
        let info: ShardInfo = match serde_json::from_str(&read(&path)?) {
            Ok(info) => info,
            Err(source) => return Err(MergeError::NotAShard { path, source }.into()),
        };
        if info.format != SHARD_FORMAT {
            return Err(MergeError::UnknownFormat {
                path,
                found: info.format,
                expected: SHARD_FORMAT,
            }
            .into());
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
            return Err(MergeError::OtherStudy {
                dir: dir.clone(),
                hash: info.provenance.input_hash.clone(),
                seed: info.provenance.seed,
                total_runs: info.total_runs,
                first: infos[0].0.clone(),
                first_hash: first.provenance.input_hash.clone(),
                first_seed: first.provenance.seed,
                first_total_runs: first.total_runs,
            }
            .into());
        }
        if info.overrides != first.overrides || info.simulator != first.simulator {
            return Err(MergeError::OtherSettings {
                dir: dir.clone(),
                simulator: info.simulator.clone(),
                overrides: info.overrides.clone(),
                first: infos[0].0.clone(),
                first_simulator: first.simulator.clone(),
                first_overrides: first.overrides.clone(),
            }
            .into());
        }
    }
    let mut next = 0;
    for (dir, info) in &infos {
        if info.range[0] != next || info.range[1] <= info.range[0] {
            let problem = if info.range[1] <= info.range[0] {
                RangeProblem::Empty
            } else if info.range[0] < next {
                RangeProblem::Overlaps
            } else {
                RangeProblem::Gap
            };
            return Err(MergeError::Range {
                dir: dir.clone(),
                start: info.range[0],
                end: info.range[1],
                problem,
                expected_start: next,
                expected_end: info.range[0].max(next),
            }
            .into());
        }
        next = info.range[1];
    }
    if next != first.total_runs {
        return Err(MergeError::MissingRuns {
            start: next,
            end: first.total_runs,
        }
        .into());
    }
    let mut text = String::new();
    for (k, (dir, info)) in infos.iter().enumerate() {
        let bytes = verify_checksum(dir, info, "study.ron")?;
        if crate::hash::fnv1a64_hex(&bytes) != first.provenance.input_hash {
            return Err(MergeError::StudyFile {
                dir: dir.clone(),
                hash: first.provenance.input_hash.clone(),
            }
            .into());
        }
        if k == 0 {
            text = String::from_utf8(bytes)
                .map_err(|_| MergeError::StudyNotText { dir: dir.clone() })?;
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
    // The table is filled shard by shard: a shard's records are reduced to the nominal
    // run's columns as soon as they are read (the first shard's nominal.csv gives them).
    let mut table: Option<(Schema, TableBuilder)> = None;
    let total = infos.iter().map(|(_, i)| i.range[1] - i.range[0]).sum();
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
                return Err(MergeError::NominalRows {
                    dir: dir.clone(),
                    rows: v.len(),
                }
                .into());
            }
        };
        same_in_every_shard(&mut nominal, nom, dir, &infos[0].0, "the nominal run")?;
        let (schema, builder) = match (&mut table, &nominal) {
            (Some(t), _) => t,
            (None, Some(n)) => {
                let schema = Schema::of(n);
                let builder = TableBuilder::new(parameters.clone(), &schema, n, total);
                table.insert((schema, builder))
            }
            (None, None) => return Err(MergeError::NoNominal.into()),
        };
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
            return Err(MergeError::RunOrder {
                dir: dir.clone(),
                row: k + 1,
                found: r.index,
                expected: info.range[0] + k,
                start: info.range[0],
                end: info.range[1],
            }
            .into());
        }
        if rows.len() != expected {
            return Err(MergeError::RunCount {
                dir: dir.clone(),
                found: rows.len(),
                expected,
                start: info.range[0],
                end: info.range[1],
            }
            .into());
        }
        for r in &rows {
            builder.push(&schema.compact(r));
        }
    }
    let (_, builder) = table.ok_or(MergeError::NoNominal)?;
    let table = builder.finish().with_labels(labels);
    // The study's geography (zones, launch site, nominal track): the same in every shard.
    let mut geo: Option<Option<StudyGeo>> = None;
    for (dir, info) in &infos {
        let bytes = verify_checksum(dir, info, "geo.json")?;
        let this: Option<StudyGeo> =
            serde_json::from_slice(&bytes).map_err(|source| MergeError::Geography {
                dir: dir.clone(),
                source,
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
    let analysis = write_full(staging.dir(), &ctx, &table, true)?;
    staging.commit()?;
    Ok(analysis)
}
