//! Merging shard directories into the full study directory (the checks are in the
//! [`crate::output`] docs).

use std::fs;
use std::path::{Path, PathBuf};

use super::Context;
use super::analysis::Analysis;
use super::full::write_full;
use super::shard::{SHARD_FORMAT, ShardInfo};
use crate::error::StudyError;
use crate::provenance::Provenance;
use crate::spec::Method;
use crate::study::RunRecord;
use crate::study_geo::StudyGeo;
use crate::table::{ResultTable, read_rows_csv};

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
    let analysis = write_full(staging.dir(), &ctx, &table, true)?;
    staging.commit()?;
    Ok(analysis)
}
