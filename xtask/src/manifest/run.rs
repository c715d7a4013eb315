//! A case run for the manifest: read, overridden and run through edl-study's in-memory API
//! ([`edl_study::in_memory::MemoryCase`], as `edl run` and the Python bindings run a case),
//! the case's JSON value, its summary and its numeric trajectory columns kept.
//!
//! Overrides replace a value of the case's JSON form by path
//! ([`edl_study::override_value::replace_value`]: a number, or a whole structure such as
//! another opening model); the overridden value is validated as a study's run is. Summary
//! values are read by edl-study's parameter paths ([`edl_study::path::ParamPath`]).

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use edl_study::CaseKind;
use edl_study::in_memory::{Column, MemoryCase};
use edl_study::path::ParamPath;
use serde_json::Value;

use super::schema::Engine;

/// A finished run: the case as JSON, the summary as JSON, and the trajectory columns.
#[derive(Debug)]
pub struct Run {
    /// The case's JSON value (defaults filled in, overrides applied).
    pub input: Value,
    /// summary.json without its provenance.
    pub summary: Value,
    /// The trajectory's column names, in trajectory.csv's order (text columns included).
    pub columns: Vec<String>,
    /// The numeric trajectory columns by name.
    pub series: BTreeMap<String, Vec<f64>>,
}

impl Run {
    /// The trajectory column `name`.
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        self.series
            .get(name)
            .map(Vec::as_slice)
            .with_context(|| format!("no trajectory column `{name}`"))
    }

    /// The time column.
    pub fn time(&self) -> Result<&[f64]> {
        self.column("time_s")
    }

    /// The number at a parameter path of the summary (`stages[0].deploy.time_s`), if there is
    /// one.
    pub fn summary_number(&self, path: &str) -> Option<f64> {
        crate::util::number_at(&self.summary, path)
    }

    /// The string at a parameter path of the summary (`stages[0].name`), if there is one.
    pub fn summary_text(&self, path: &str) -> Option<&str> {
        ParamPath::parse(path).ok()?.get_text(&self.summary).ok()
    }
}

/// Runs one case file with overrides (`(path, JSON text of the new value)`).
pub fn run_file(engine: Engine, path: &Path, overrides: &[(String, String)]) -> Result<Run> {
    let loaded = MemoryCase::load(path).map_err(|e| anyhow!("{e}"))?;
    let kind = match engine {
        Engine::ParSim => CaseKind::ParSim,
        Engine::TumSim => CaseKind::TumSim,
    };
    if loaded.kind() != kind {
        bail!(
            "{} is a {:?} case, the manifest says {engine:?}",
            path.display(),
            loaded.kind()
        );
    }
    let case = if overrides.is_empty() {
        loaded
    } else {
        let mut value = loaded.value().clone();
        for (at, text) in overrides {
            let new: Value = serde_json::from_str(text)
                .with_context(|| format!("override `{at}`: bad JSON `{text}`"))?;
            edl_study::override_value::replace_value(&mut value, at, new)
                .with_context(|| format!("override `{at}`"))?;
        }
        let name = format!("{} (overridden)", path.display());
        MemoryCase::from_value(value, Some(kind), loaded.base_dir(), &name)
            .map_err(|e| anyhow!("{e}"))?
    };
    let data = case.run().map_err(|e| anyhow!("{e}"))?;
    let mut columns = Vec::new();
    let mut series = BTreeMap::new();
    for (name, column) in data.trajectory {
        if let Column::Numbers(v) = column {
            series.insert(name.clone(), v);
        }
        columns.push(name);
    }
    Ok(Run {
        input: case.value().clone(),
        summary: data.summary,
        columns,
        series,
    })
}
