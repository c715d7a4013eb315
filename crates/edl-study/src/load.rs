//! Reading case and study files, and running a study into a directory.
//!
//! [`check_study`] is what `edl check` does with a study and [`run_study`] what `edl study`
//! does before its first indexed run: load and validate the study and its base case (sizes,
//! paths, distributions, correlations: [`Study::new`]), run the nominal case once and check
//! the metric names of the constraints, the objective and the key metrics against it. So a
//! study that passes `check` is not rejected by `study` for input reasons.
//!
//! [`Overrides`] (`--max-steps`, `--max-wall-time-s`) replace the run budget of the case
//! (`budget.max_steps`, `budget.max_wall_time_s`) by parameter path, in every run of a study.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use edl_core::budget::{MAX_STEPS_BOUNDS, MAX_WALL_TIME_BOUNDS};
use edl_core::limits::format_number;
use serde_json::Value;

use crate::error::{CaseFailure, StudyError};
use crate::output::{self, Analysis, Context};
use crate::path::ParamPath;
use crate::provenance::Provenance;
use crate::sim::Simulator;
use crate::spec::{Base, StudyFile};
use crate::study::{RunRecord, Study};
use crate::table::{ResultTable, Schema, TableBuilder};

/// Which simulator a case file is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CaseKind {
    /// `ParSimCase(` …
    ParSim,
    /// `TumSimCase(` …
    TumSim,
    /// `FlightCase(` … (edl-flight: TumSim's free fall, then ParSim's canopies)
    Flight,
}

/// Skips whitespace, `//` and `/* */` comments and `#![…]` RON attributes; returns the byte
/// offset of the first item.
fn first_item(text: &str) -> usize {
    let b = text.as_bytes();
    let mut i = 0;
    loop {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if let Some(end) = edl_core::source_location::comment_end(b, i) {
            i = end;
        } else if b[i..].starts_with(b"#![") {
            while i < b.len() && b[i] != b']' {
                i += 1;
            }
            i = (i + 1).min(b.len());
        } else {
            return i;
        }
    }
}

/// The name of the first RON item of a file (`ParSimCase`, `TumSimCase`, `Study`, …), after
/// comments and attributes; empty if the file does not start with a name.
pub fn first_item_name(text: &str) -> String {
    text[first_item(text)..]
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// The kind of a case file from its first RON item (`ParSimCase(`, `TumSimCase(` or
/// `FlightCase(`).
pub fn detect_case_kind(text: &str, file: &str) -> Result<CaseKind, StudyError> {
    let at = first_item(text);
    let rest = &text[at..];
    let ident: String = rest
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect();
    let after = rest[ident.len()..].trim_start();
    let (line, column) = crate::error::line_col(text, at);
    match (ident.as_str(), after.starts_with('(')) {
        ("ParSimCase", true) => Ok(CaseKind::ParSim),
        ("TumSimCase", true) => Ok(CaseKind::TumSim),
        ("FlightCase", true) => Ok(CaseKind::Flight),
        _ => {
            let found: String = rest.chars().take(24).take_while(|&c| c != '\n').collect();
            let hint = if ident == "Study" {
                " (this is a study file: use `edl study`)".to_string()
            } else {
                String::new()
            };
            Err(StudyError::UnknownCaseKind {
                file: file.to_string(),
                line,
                column,
                found,
                hint,
            })
        }
    }
}

/// Parses a study file's text.
pub fn parse_study_text(text: &str, file: &str) -> Result<StudyFile, StudyError> {
    ron::Options::default()
        .from_str::<StudyFile>(text)
        .map_err(|e| StudyError::Parse {
            file: file.to_string(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })
}

fn read(path: &Path) -> Result<String, StudyError> {
    std::fs::read_to_string(path).map_err(|e| StudyError::read(path, e))
}

/// Loads a case file into its simulator and its JSON value (validated). The simulator resolves
/// relative file paths in the case against the case file's folder.
pub fn load_case_value(path: &Path) -> Result<(Arc<dyn Simulator>, serde_json::Value), StudyError> {
    let text = read(path)?;
    let file = path.display().to_string();
    let dir = path.parent();
    match detect_case_kind(&text, &file)? {
        CaseKind::ParSim => {
            let case = edl_parsim::ParSimCase::from_ron_str_in(&text, &file, dir)
                .map_err(CaseFailure::from)?;
            let value =
                serde_json::to_value(&case).map_err(|e| crate::single::json_failure(&file, e))?;
            Ok((Arc::new(crate::sim::parsim().with_base_dir(dir)), value))
        }
        CaseKind::TumSim => {
            let case = edl_tumsim::TumSimCase::from_ron_str_in(&text, &file, dir)
                .map_err(CaseFailure::from)?;
            let value =
                serde_json::to_value(&case).map_err(|e| crate::single::json_failure(&file, e))?;
            Ok((Arc::new(crate::sim::tumsim().with_base_dir(dir)), value))
        }
        CaseKind::Flight => {
            let case = edl_flight::FlightCase::from_ron_str_in(&text, &file, dir)
                .map_err(CaseFailure::from)?;
            let value =
                serde_json::to_value(&case).map_err(|e| crate::single::json_failure(&file, e))?;
            Ok((Arc::new(crate::sim::flight().with_base_dir(dir)), value))
        }
    }
}

/// Command-line overrides of the case of a run, or of every run of a study: the run budget.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// `--max-steps`: replaces `budget.max_steps`.
    pub max_steps: Option<u64>,
    /// `--max-wall-time-s`: replaces `budget.max_wall_time_s`.
    pub max_wall_time_s: Option<f64>,
}

impl Overrides {
    /// (argument, case path, JSON value, value as a number, allowed range) of each override.
    fn entries(
        &self,
    ) -> Vec<(
        &'static str,
        &'static str,
        Value,
        f64,
        edl_core::limits::Bounds,
    )> {
        let mut out = Vec::new();
        if let Some(n) = self.max_steps {
            out.push((
                "--max-steps",
                "budget.max_steps",
                Value::from(n),
                n as f64,
                MAX_STEPS_BOUNDS,
            ));
        }
        if let Some(t) = self.max_wall_time_s {
            let json = serde_json::Number::from_f64(t).map_or(Value::Null, Value::Number);
            out.push((
                "--max-wall-time-s",
                "budget.max_wall_time_s",
                json,
                t,
                MAX_WALL_TIME_BOUNDS,
            ));
        }
        out
    }

    /// Checks each value against its allowed range.
    pub fn check(&self) -> Result<(), StudyError> {
        for (argument, _, _, x, bounds) in self.entries() {
            bounds.check(x).map_err(|reason| StudyError::Argument {
                argument: argument.into(),
                message: format!("{} {reason}", format_number(x)),
            })?;
        }
        Ok(())
    }

    /// Writes the overrides into a case (its JSON value), by parameter path.
    pub fn apply(&self, case: &mut Value) -> Result<(), StudyError> {
        self.check()?;
        for (argument, path, json, _, _) in self.entries() {
            ParamPath::parse(path)
                .and_then(|p| p.set_json(case, json))
                .map_err(|e| StudyError::Argument {
                    argument: argument.into(),
                    message: format!("the case has no `{path}`: {e}"),
                })?;
        }
        Ok(())
    }

    /// `path=value` labels for shard.json and the report (values exactly as given).
    pub fn labels(&self) -> Vec<String> {
        self.entries()
            .into_iter()
            .map(|(_, path, json, _, _)| format!("{path}={json}"))
            .collect()
    }
}

/// Loads and validates a study file (its base case too).
pub fn load_study(path: &Path) -> Result<Study, StudyError> {
    load_study_with(path, &Overrides::default())
}

/// Loads and validates a study file with command-line overrides of every run's case.
pub fn load_study_with(path: &Path, overrides: &Overrides) -> Result<Study, StudyError> {
    overrides.check()?;
    let text = read(path)?;
    let file = path.display().to_string();
    load_study_text(
        text,
        file,
        path.parent().unwrap_or(Path::new("")),
        overrides,
    )
}

/// [`load_study_with`] for a study's text held in memory: `file` names it in errors, and a
/// base case file and the relative paths of an inline base case are relative to `dir` (the
/// study file's folder for a file).
pub fn load_study_text(
    text: String,
    file: String,
    dir: &Path,
    overrides: &Overrides,
) -> Result<Study, StudyError> {
    overrides.check()?;
    let spec = parse_study_text(&text, &file)?;
    let (sim, mut base): (Arc<dyn Simulator>, serde_json::Value) = match &spec.base {
        Base::File(rel) => {
            let case_path = dir.join(rel);
            let problem = if case_path.is_dir() {
                Some("is a directory, not a case file")
            } else if !case_path.exists() {
                Some("does not exist")
            } else {
                None
            };
            if let Some(problem) = problem {
                let (line, column) =
                    crate::error::locate_path(&text, &["base", &format!("\"{rel}\"")])
                        .unwrap_or((1, 1));
                return Err(StudyError::Invalid {
                    file,
                    line: Some(line),
                    column: Some(column),
                    field: "base".into(),
                    message: format!(
                        "the base case {} {problem} (paths are relative to the study file)",
                        case_path.display()
                    ),
                });
            }
            load_case_value(&case_path)?
        }
        // An inline case's relative paths are relative to the study file.
        Base::ParSim(case) => {
            case.validate().map_err(|source| CaseFailure::Base {
                file: file.to_string(),
                source,
            })?;
            let value =
                serde_json::to_value(case).map_err(|e| crate::single::json_failure(&file, e))?;
            (
                Arc::new(crate::sim::parsim().with_base_dir(Some(dir))),
                value,
            )
        }
        Base::TumSim(case) => {
            case.validate().map_err(|source| CaseFailure::Base {
                file: file.to_string(),
                source,
            })?;
            let value =
                serde_json::to_value(case).map_err(|e| crate::single::json_failure(&file, e))?;
            (
                Arc::new(crate::sim::tumsim().with_base_dir(Some(dir))),
                value,
            )
        }
    };
    overrides.apply(&mut base)?;
    let mut study = Study::new(spec, text, file, sim, base)?;
    study.overrides = overrides.labels();
    Ok(study)
}

/// What `edl check` does with a study file: load and validate it, run the nominal case and
/// check the metric names against it. Returns the study and the nominal run.
pub fn check_study(path: &Path, overrides: &Overrides) -> Result<(Study, RunRecord), StudyError> {
    let study = load_study_with(path, overrides)?;
    let nominal = study.run_nominal_checked()?;
    crate::study_geo::StudyGeo::prepare(&study, &nominal, false)?;
    Ok((study, nominal))
}

/// How to run a study. The default: every run on rayon's threads, with report.html.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Worker threads (None: rayon's default, one per core).
    pub threads: Option<usize>,
    /// Only these runs (a shard); None: all, with the full outputs.
    pub runs: Option<Range<usize>>,
    /// Write report.html with the full outputs (default true; `edl study --no-report`
    /// clears it, and the other outputs stay byte for byte the same). A shard has no
    /// report either way: `edl study merge` writes it.
    pub html_report: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            threads: None,
            runs: None,
            html_report: true,
        }
    }
}

/// What a study run wrote.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    /// The results.
    pub table: ResultTable,
    /// The analysis (None for a shard).
    pub analysis: Option<Analysis>,
    /// Output directory.
    pub dir: PathBuf,
}

/// Parses `A..B` (B exclusive).
pub fn parse_range(text: &str) -> Result<Range<usize>, String> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| format!("`{text}` is not a range A..B"))?;
    let a = a
        .trim()
        .parse::<usize>()
        .map_err(|_| format!("`{a}` in `{text}` is not a run index"))?;
    let b = b
        .trim()
        .parse::<usize>()
        .map_err(|_| format!("`{b}` in `{text}` is not a run index"))?;
    if b <= a {
        return Err(format!("the range {a}..{b} is empty"));
    }
    Ok(a..b)
}

/// Most worker threads of one study.
pub const MAX_THREADS: usize = 1024;

impl RunOptions {
    /// Checks the thread count (1 ..= [`MAX_THREADS`]) and the run range against the study.
    pub fn check(&self, study: &Study) -> Result<(), StudyError> {
        if let Some(n) = self.threads {
            if n == 0 || n > MAX_THREADS {
                return Err(StudyError::Argument {
                    argument: "--threads".into(),
                    message: format!("{n} must lie in [1, {MAX_THREADS}]"),
                });
            }
        }
        let total = study.len();
        if let Some(r) = &self.runs {
            if r.end > total || r.start >= r.end {
                return Err(StudyError::Argument {
                    argument: "--runs".into(),
                    message: format!(
                        "the range {}..{} is empty or goes past the {total} runs of {}",
                        r.start, r.end, study.file
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Runs `f` on a rayon pool of `threads` workers (or the global pool).
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<T, StudyError> {
    match threads {
        None => Ok(f()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n.clamp(1, MAX_THREADS))
                .build()
                .map_err(|e| StudyError::Argument {
                    argument: "--threads".into(),
                    message: format!("cannot start {n} threads: {e}"),
                })?;
            Ok(pool.install(f))
        }
    }
}

/// Runs a loaded study (or one shard of it) and writes its outputs into `dir`.
/// The nominal run comes first: if the constraint, objective or key-metric names are not among
/// its metrics, that is an input error and nothing is written. The outputs are staged beside
/// `dir` and moved into place when complete ([`crate::staging`]).
pub fn run_study(
    study: &Study,
    dir: &Path,
    options: &RunOptions,
    progress: Option<&(dyn Fn() + Sync)>,
) -> Result<StudyOutcome, StudyError> {
    run_study_until(study, dir, options, progress, None)
}

/// [`run_study`] stopping early when `cancel` is set ([`Study::execute_until`]): then
/// nothing is written, `dir` is left as it was and the error is [`StudyError::Interrupted`].
pub fn run_study_until(
    study: &Study,
    dir: &Path,
    options: &RunOptions,
    progress: Option<&(dyn Fn() + Sync)>,
    cancel: Option<&AtomicBool>,
) -> Result<StudyOutcome, StudyError> {
    options.check(study)?;
    let total = study.len();
    let range = options.runs.clone().unwrap_or(0..total);
    let nominal = study.run_nominal_checked()?;
    let geo = crate::study_geo::StudyGeo::prepare(study, &nominal, true)?;
    let staging = crate::staging::Staging::begin(dir)?;
    let table = execute_table(
        study,
        &nominal,
        options.threads,
        range.clone(),
        progress,
        cancel,
    )?;
    let dir_of_study = Path::new(&study.file).parent().map(Path::to_path_buf);
    let provenance = Provenance::new(study.text.as_bytes(), study.seed(), dir_of_study.as_deref());
    let ctx = Context {
        spec: &study.spec,
        text: &study.text,
        provenance: &provenance,
        simulator: study.simulator_name(),
        overrides: &study.overrides,
        geo: Some(&geo),
    };
    let analysis = if options.runs.is_some() {
        output::write_shard(staging.dir(), &ctx, &table, total, [range.start, range.end])?;
        None
    } else {
        Some(output::write_full(
            staging.dir(),
            &ctx,
            &table,
            options.html_report,
        )?)
    };
    staging.commit()?;
    Ok(StudyOutcome {
        table,
        analysis,
        dir: dir.to_path_buf(),
    })
}

/// The indexed runs `range` of a study on `threads` workers ([`with_threads`]) as a table with
/// its nominal run: each run is reduced to the nominal run's metric columns on the worker that
/// ran it ([`Study::execute_compact`]) and appended in index order ([`TableBuilder`], room reserved
/// for the whole range), so a run's metric names never outlive it. `cancel`, when given, is
/// checked between chunks of runs ([`Study::execute_chunks`]): once set, the result is
/// [`StudyError::Interrupted`]. Parameter names and the strings of string parameters come
/// from the study.
pub fn execute_table(
    study: &Study,
    nominal: &RunRecord,
    threads: Option<usize>,
    range: Range<usize>,
    progress: Option<&(dyn Fn() + Sync)>,
    cancel: Option<&AtomicBool>,
) -> Result<ResultTable, StudyError> {
    let parameters: Vec<String> = study
        .parameters()
        .iter()
        .map(|p| p.path.as_str().to_string())
        .collect();
    let labels = study
        .parameters()
        .iter()
        .map(|p| p.labels().map(<[String]>::to_vec))
        .collect();
    let schema = Schema::of(nominal);
    let mut builder = TableBuilder::new(parameters, &schema, nominal, range.len());
    let done = with_threads(threads, || {
        study.execute_compact(range, progress, cancel, &schema, &mut |chunk| {
            for run in &chunk {
                builder.push(run);
            }
        })
    })?;
    if !done {
        return Err(StudyError::Interrupted);
    }
    Ok(builder.finish().with_labels(labels))
}
