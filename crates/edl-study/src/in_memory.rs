//! Cases and studies as data, for library front ends (the Python bindings): a case read from a
//! file or built from its JSON value, a run's trajectory, events and summary as columns, and a
//! study's result table and analysis, without writing a file.
//!
//! Nothing here is a second implementation; each step is the one the command line uses:
//! - a case file is read, recognised ([`detect_case_kind`]) and parsed and validated with its
//!   files by `ParSimCase::from_ron_str_in` / `TumSimCase::from_ron_str_in`, as `edl run` and
//!   `edl check` do, with the same errors; a JSON value (the case's serde shape, the one a
//!   study overrides by path) is deserialised and validated with its files (`validate_in`),
//!   as a study's run is ([`crate::sim`]);
//! - a run is `edl_parsim::run_in` / `edl_tumsim::run_in`, as in [`crate::single`], and its
//!   summary is serialised by [`crate::finite::to_value`] (a non-finite number fails the run):
//!   summary.json without its `provenance`;
//! - the trajectory columns are the simulator's own (`trajectory_columns`, `series`, and for
//!   ParSim the `phase` labels); the events are the rows of the simulator's events.csv writer,
//!   each column read back as numbers when every cell is a finite number (Rust prints an f64
//!   in a form that reads back to the same bits) and as text otherwise;
//! - [`MemoryCase::write`] is [`crate::single::run_case`]: the run is repeated (runs are
//!   deterministic) and writes exactly what `edl run` writes. A case built from a value has no
//!   file: its RON text (`to_ron_string`, which the parser reads back) is written to a hidden
//!   file `.edl-case-<pid>-<n>.ron` in the folder its relative paths are resolved against
//!   (so they keep their meaning), run, and removed; summary.json's `input_hash` is then that
//!   text's hash;
//! - a study from a value: the value is deserialised as a [`StudyFile`], written as RON and
//!   loaded by [`load_study_text`] (the loader of study files); a study is run in memory by
//!   [`run_study_in_memory`]: [`Study::run_nominal_checked`], [`execute_table`] (with the
//!   cancellation flag) and [`crate::output::analyse_with`], as
//!   [`crate::load::run_study_until`] does before writing.
//!
//! Errors of a case are [`CaseProblem`]s: the message the command line prints, and its file,
//! line, column and field apart.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use edl_core::warning::Warning;
use serde::Deserialize;
use serde_json::Value;

use crate::error::{CaseFailure, RunError, StudyError};
use crate::load::{
    CaseKind, Overrides, RunOptions, detect_case_kind, execute_table, load_study_text,
};
use crate::output::Analysis;
use crate::spec::StudyFile;
use crate::study::Study;
use crate::table::ResultTable;

/// A bad case (or study) input, located: the message the command line prints, and its parts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CaseProblem {
    /// The file (`<dict>`-like placeholder for a value, empty when unknown).
    pub file: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// 1-based column, where known.
    pub column: Option<usize>,
    /// The field path at fault (`stages[0].area_m2`), where known.
    pub field: Option<String>,
    /// What is wrong: the full message without its `file:line:column: ` prefix.
    pub message: String,
    /// The full message, as `edl check` prints it.
    pub text: String,
}

impl std::fmt::Display for CaseProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::error::Error for CaseProblem {}

/// Splits `file:line:column: rest` (the location prefix of every located message of the
/// crates); None when `text` does not start that way.
fn split_location(text: &str) -> Option<(String, usize, usize, String)> {
    // The first `:<digits>:<digits>: ` (a file name may itself hold colons).
    let bytes = text.as_bytes();
    let mut from = 0;
    while let Some(k) = text[from..].find(':') {
        let at = from + k;
        let digits = |start: usize| {
            let n = bytes[start..]
                .iter()
                .take_while(|b| b.is_ascii_digit())
                .count();
            (n > 0).then(|| (text[start..start + n].parse::<usize>().ok(), start + n))
        };
        if let Some((Some(line), after_line)) = digits(at + 1) {
            if bytes.get(after_line) == Some(&b':') {
                if let Some((Some(column), after_col)) = digits(after_line + 1) {
                    if let Some(rest) = text[after_col..].strip_prefix(": ") {
                        return Some((text[..at].to_string(), line, column, rest.to_string()));
                    }
                }
            }
        }
        from = at + 1;
    }
    None
}

impl CaseProblem {
    /// A problem from a located message (`file:line:column: message`), or one with only a
    /// message and `file` when it is not located.
    pub fn from_message(text: String, file: &str, field: Option<String>) -> Self {
        match split_location(&text) {
            Some((f, line, column, message)) => Self {
                file: f,
                line: Some(line),
                column: Some(column),
                field,
                message,
                text,
            },
            None => Self {
                file: file.to_string(),
                line: None,
                column: None,
                field,
                message: text.clone(),
                text,
            },
        }
    }

    /// The problem of a case file either simulator rejected (one [`edl_core::case_error`] type).
    fn case(e: &edl_core::case_error::CaseError, file: &str) -> Self {
        let text = e.to_string();
        let field = e.field().map(str::to_string);
        match e.location() {
            Some(loc) => {
                let prefix = format!("{loc}: ");
                Self {
                    file: loc.file.clone(),
                    line: loc.line,
                    column: loc.column,
                    field,
                    message: text.strip_prefix(&prefix).unwrap_or(&text).to_string(),
                    text,
                }
            }
            None => Self::from_message(text, file, field),
        }
    }

    /// The problem of a study error that is about the input (None for a failed run, an
    /// output that could not be written, an interruption).
    pub fn from_study_error(e: &StudyError) -> Option<Self> {
        if !e.is_input_error() {
            return None;
        }
        let text = e.to_string();
        Some(match e {
            StudyError::Parse {
                file,
                line,
                column,
                message,
            } => Self {
                file: file.clone(),
                line: Some(*line),
                column: Some(*column),
                field: None,
                message: message.clone(),
                text,
            },
            StudyError::Invalid {
                file,
                line,
                column,
                field,
                message,
            } => Self {
                file: file.clone(),
                line: *line,
                column: *column,
                field: Some(field.clone()),
                message: message.clone(),
                text,
            },
            StudyError::UnknownCaseKind {
                file, line, column, ..
            } => Self {
                file: file.clone(),
                line: Some(*line),
                column: Some(*column),
                field: None,
                message: split_location(&text).map_or_else(|| text.clone(), |(_, _, _, m)| m),
                text,
            },
            StudyError::Read { path, source } => Self {
                file: path.display().to_string(),
                line: None,
                column: None,
                field: None,
                message: format!("cannot read: {source}"),
                text,
            },
            StudyError::Argument { argument, message } => Self {
                file: String::new(),
                line: None,
                column: None,
                field: Some(argument.clone()),
                message: message.clone(),
                text,
            },
            // A case's own message (`file:line:column: … (field `x`)` or `… field `x` = …`).
            _ => {
                let field = field_of_message(&text);
                Self::from_message(text, "", field)
            }
        })
    }
}

/// The field a case message names: `field `x`` or `(field `x`)`.
fn field_of_message(text: &str) -> Option<String> {
    let start = text.find("field `")? + "field `".len();
    let len = text[start..].find('`')?;
    Some(text[start..start + len].to_string())
}

/// The typed case of a [`MemoryCase`].
#[derive(Clone, Debug)]
pub enum TypedCase {
    /// A ParSim case.
    ParSim(Box<edl_parsim::ParSimCase>),
    /// A TumSim case.
    TumSim(Box<edl_tumsim::TumSimCase>),
    /// A flight case (edl-flight).
    Flight(Box<edl_flight::FlightCase>),
}

/// A validated case held in memory.
#[derive(Clone, Debug)]
pub struct MemoryCase {
    case: TypedCase,
    value: Value,
    base_dir: Option<PathBuf>,
    /// The case file and its text, when the case was read from one.
    source: Option<(PathBuf, String)>,
}

/// One column of a trajectory or event table.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// A numeric column.
    Numbers(Vec<f64>),
    /// A text column (the event names).
    Text(Vec<String>),
    /// A text column of few distinct values (ParSim's `phase`): the values, and for each
    /// row the position of its value among them.
    Labels(Vec<String>, Vec<u32>),
}

impl Column {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::Numbers(v) => v.len(),
            Column::Text(v) => v.len(),
            Column::Labels(_, codes) => codes.len(),
        }
    }

    /// Whether the column has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The text of row `i` of a text column (None for numbers or past the end).
    pub fn text(&self, i: usize) -> Option<&str> {
        match self {
            Column::Numbers(_) => None,
            Column::Text(v) => v.get(i).map(String::as_str),
            Column::Labels(labels, codes) => codes
                .get(i)
                .and_then(|&c| labels.get(c as usize))
                .map(String::as_str),
        }
    }
}

/// A text column of few distinct values as [`Column::Labels`].
fn labels<'a>(texts: impl IntoIterator<Item = &'a str>) -> Column {
    let mut labels: Vec<&str> = Vec::new();
    let codes = texts
        .into_iter()
        .map(|t| match labels.iter().position(|l| *l == t) {
            Some(k) => k as u32,
            None => {
                labels.push(t);
                (labels.len() - 1) as u32
            }
        })
        .collect();
    Column::Labels(labels.into_iter().map(str::to_string).collect(), codes)
}

/// What one run produced, as data.
#[derive(Clone, Debug)]
pub struct CaseData {
    /// The trajectory columns, in trajectory.csv's order.
    pub trajectory: Vec<(String, Column)>,
    /// The event columns, in events.csv's order.
    pub events: Vec<(String, Column)>,
    /// summary.json without `provenance`.
    pub summary: Value,
    /// The simulator's short report (what `edl run` prints).
    pub report: String,
    /// The warnings of the run (also in the summary under `warnings`).
    pub warnings: Vec<Warning>,
}

/// Counter of the hidden case files of [`MemoryCase::write`] within this process.
static HIDDEN_CASES: AtomicU64 = AtomicU64::new(0);

impl MemoryCase {
    /// Reads and validates a case file (relative paths in it against its folder), as `edl run`
    /// does.
    pub fn load(path: &Path) -> Result<Self, Box<CaseProblem>> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| {
                CaseProblem::from_study_error(&StudyError::Read {
                    path: path.to_path_buf(),
                    source: e,
                })
                .unwrap_or_else(|| CaseProblem::from_message(file.clone(), &file, None))
            })
            .map_err(Box::new)?;
        let dir = path.parent();
        let kind = detect_case_kind(&text, &file)
            .map_err(|e| {
                CaseProblem::from_study_error(&e)
                    .unwrap_or_else(|| CaseProblem::from_message(e.to_string(), &file, None))
            })
            .map_err(Box::new)?;
        let case = match kind {
            CaseKind::ParSim => TypedCase::ParSim(Box::new(
                edl_parsim::ParSimCase::from_ron_str_in(&text, &file, dir)
                    .map_err(|e| Box::new(CaseProblem::case(&e, &file)))?,
            )),
            CaseKind::TumSim => TypedCase::TumSim(Box::new(
                edl_tumsim::TumSimCase::from_ron_str_in(&text, &file, dir)
                    .map_err(|e| Box::new(CaseProblem::case(&e, &file)))?,
            )),
            CaseKind::Flight => TypedCase::Flight(Box::new(
                edl_flight::FlightCase::from_ron_str_in(&text, &file, dir)
                    .map_err(|e| Box::new(CaseProblem::case(&e, &file)))?,
            )),
        };
        let value = case_value(&case, &file)?;
        Ok(Self {
            case,
            value,
            base_dir: dir.map(Path::to_path_buf),
            source: Some((path.to_path_buf(), text)),
        })
    }

    /// A case from its JSON value, validated with its files (relative paths against
    /// `base_dir`; None: the working directory). `kind` None: a TumSim case when the value
    /// has a `stop` field (TumSim requires one, ParSim has none), a flight when it has a
    /// `free_fall` field, ParSim otherwise. `name`
    /// stands for the file in errors (e.g. `<dict>`).
    pub fn from_value(
        value: Value,
        kind: Option<CaseKind>,
        base_dir: Option<&Path>,
        name: &str,
    ) -> Result<Self, Box<CaseProblem>> {
        let kind = kind.unwrap_or(if value.get("stop").is_some() {
            CaseKind::TumSim
        } else if value.get("free_fall").is_some() {
            CaseKind::Flight
        } else {
            CaseKind::ParSim
        });
        // A value has no lines: the problem names `name`, the field and the message.
        let bad = |message: String, field: Option<String>| {
            Box::new(CaseProblem {
                file: name.to_string(),
                line: None,
                column: None,
                field: field.or_else(|| field_of_message(&message)),
                text: format!("{name}: {message}"),
                message,
            })
        };
        // The simulators' validation errors of a case built in code start with `<case>: `.
        let unplaced = |text: String| {
            text.strip_prefix("<case>: ")
                .map_or(text.clone(), str::to_string)
        };
        let case = match kind {
            CaseKind::ParSim => {
                let c = edl_parsim::ParSimCase::deserialize(&value)
                    .map_err(|e| bad(format!("not a ParSim case: {e}"), None))?;
                c.validate_in(base_dir)
                    .map_err(|e| bad(unplaced(e.to_string()), e.field().map(str::to_string)))?;
                TypedCase::ParSim(Box::new(c))
            }
            CaseKind::TumSim => {
                let c = edl_tumsim::TumSimCase::deserialize(&value)
                    .map_err(|e| bad(format!("not a TumSim case: {e}"), None))?;
                c.validate_in(base_dir)
                    .map_err(|e| bad(unplaced(e.to_string()), e.field().map(str::to_string)))?;
                TypedCase::TumSim(Box::new(c))
            }
            CaseKind::Flight => {
                let c = edl_flight::FlightCase::deserialize(&value)
                    .map_err(|e| bad(format!("not a flight case: {e}"), None))?;
                c.validate_in(base_dir)
                    .map_err(|e| bad(unplaced(e.to_string()), e.field().map(str::to_string)))?;
                TypedCase::Flight(Box::new(c))
            }
        };
        // The value of the typed case: defaults filled in, as `to_dict` shows it.
        let value = case_value(&case, name)?;
        Ok(Self {
            case,
            value,
            base_dir: base_dir.map(Path::to_path_buf),
            source: None,
        })
    }

    /// The simulator of the case.
    pub fn kind(&self) -> CaseKind {
        match self.case {
            TypedCase::ParSim(_) => CaseKind::ParSim,
            TypedCase::TumSim(_) => CaseKind::TumSim,
            TypedCase::Flight(_) => CaseKind::Flight,
        }
    }

    /// The typed case.
    pub fn typed(&self) -> &TypedCase {
        &self.case
    }

    /// The case's JSON value (every field, defaults included).
    pub fn value(&self) -> &Value {
        &self.value
    }

    /// The folder relative paths in the case are resolved against (None: the working
    /// directory).
    pub fn base_dir(&self) -> Option<&Path> {
        self.base_dir.as_deref()
    }

    /// The case file, when the case was read from one.
    pub fn file(&self) -> Option<&Path> {
        self.source.as_ref().map(|(p, _)| p.as_path())
    }

    /// Runs the case; returns its trajectory, events and summary as data.
    pub fn run(&self) -> Result<CaseData, StudyError> {
        let dir = self.base_dir.as_deref();
        match &self.case {
            TypedCase::ParSim(c) => {
                let out = edl_parsim::run_in(c, dir).map_err(RunError::from)?;
                let mut trajectory = Vec::new();
                for name in out.trajectory_columns() {
                    let column = match out.series(&name) {
                        Some(v) => Column::Numbers(v),
                        None => labels(out.phase_labels()),
                    };
                    trajectory.push((name, column));
                }
                Ok(CaseData {
                    trajectory,
                    events: event_columns(|w| out.write_events_csv(w))?,
                    summary: summary_value(out.summary())?,
                    report: out.print_report(),
                    warnings: out.summary().warnings.clone(),
                })
            }
            TypedCase::TumSim(c) => {
                let out = edl_tumsim::run_in(c, dir).map_err(RunError::from)?;
                let mut trajectory = Vec::new();
                for name in out.trajectory_columns() {
                    let column = out
                        .series(&name)
                        .ok_or_else(|| StudyError::Run(RunError::NoColumn(name.to_string())))?;
                    trajectory.push((name, Column::Numbers(column)));
                }
                Ok(CaseData {
                    trajectory,
                    events: event_columns(|w| out.write_events_csv(w))?,
                    summary: summary_value(out.summary())?,
                    report: out.print_report(),
                    warnings: out.summary().warnings.clone(),
                })
            }
            TypedCase::Flight(c) => {
                let out = edl_flight::run_in(c, dir).map_err(RunError::from)?;
                // The columns with a value in every row of both phases (a column of one phase
                // only, the 6DOF attitude or ParSim's forces, is in trajectory.csv, with empty
                // fields where it has none: never a NaN here).
                let mut trajectory = Vec::new();
                for name in out.trajectory_columns() {
                    match out.series(&name) {
                        Some(v) => {
                            if let Some(v) = v.into_iter().collect::<Option<Vec<f64>>>() {
                                trajectory.push((name, Column::Numbers(v)));
                            }
                        }
                        None => trajectory.push((name, labels(out.phase_labels()))),
                    }
                }
                Ok(CaseData {
                    trajectory,
                    events: event_columns(|w| out.write_events_csv(w))?,
                    summary: summary_value(out.summary())?,
                    report: out.print_report(),
                    warnings: out.summary().descent.warnings.clone(),
                })
            }
        }
    }

    /// Runs the case and writes what `edl run` writes into `dir` ([`crate::single::run_case`]).
    pub fn write(&self, dir: &Path) -> Result<crate::single::CaseRun, StudyError> {
        if let Some((path, _)) = &self.source {
            return crate::single::run_case(path, dir, &Overrides::default());
        }
        let text = match &self.case {
            TypedCase::ParSim(c) => c.to_ron_string(),
            TypedCase::TumSim(c) => c.to_ron_string().map_err(CaseFailure::from)?,
            TypedCase::Flight(c) => c.to_ron_string().map_err(CaseFailure::from)?,
        };
        let folder = self.base_dir.clone().unwrap_or_else(|| PathBuf::from("."));
        let n = HIDDEN_CASES.fetch_add(1, Ordering::Relaxed);
        let hidden = folder.join(format!(".edl-case-{}-{n}.ron", std::process::id()));
        std::fs::write(&hidden, text.as_bytes()).map_err(|e| StudyError::Io {
            path: hidden.clone(),
            source: e,
        })?;
        let result = crate::single::run_case(&hidden, dir, &Overrides::default());
        let removed = std::fs::remove_file(&hidden);
        let run = result?;
        removed.map_err(|e| StudyError::Io {
            path: hidden,
            source: e,
        })?;
        Ok(run)
    }
}

fn case_value(case: &TypedCase, file: &str) -> Result<Value, Box<CaseProblem>> {
    match case {
        TypedCase::ParSim(c) => serde_json::to_value(c),
        TypedCase::TumSim(c) => serde_json::to_value(c),
        TypedCase::Flight(c) => serde_json::to_value(c),
    }
    .map_err(|e| {
        Box::new(CaseProblem::from_message(
            format!("{file}: {e}"),
            file,
            None,
        ))
    })
}

fn summary_value<S: serde::Serialize>(summary: &S) -> Result<Value, StudyError> {
    crate::finite::to_value(summary)
        .map_err(|e| StudyError::non_finite(None, Some(crate::error::NON_FINITE_RESULT), e))
}

/// The columns of an events CSV written by `write`: numbers where every cell of a column is a
/// finite number, text otherwise.
fn event_columns(
    write: impl FnOnce(&mut Vec<u8>) -> std::io::Result<()>,
) -> Result<Vec<(String, Column)>, StudyError> {
    let mut buf = Vec::new();
    let fail = |e: csv::Error| StudyError::Run(RunError::Events(e));
    write(&mut buf).map_err(|e| fail(e.into()))?;
    let mut reader = csv::ReaderBuilder::new().from_reader(buf.as_slice());
    let names: Vec<String> = reader
        .headers()
        .map_err(fail)?
        .iter()
        .map(str::to_string)
        .collect();
    let mut cells: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    for record in reader.records() {
        let record = record.map_err(fail)?;
        for (k, cell) in record.iter().enumerate().take(names.len()) {
            cells[k].push(cell.to_string());
        }
    }
    Ok(names
        .into_iter()
        .zip(cells)
        .map(|(name, cells)| {
            let numbers: Option<Vec<f64>> = cells
                .iter()
                .map(|c| c.parse::<f64>().ok().filter(|x| x.is_finite()))
                .collect();
            let column = match numbers {
                Some(v) => Column::Numbers(v),
                None => Column::Text(cells),
            };
            (name, column)
        })
        .collect())
}

/// Loads a study from its JSON value (the serde shape of a study file: `{"base": {"File":
/// "case.ron"}, "method": {"MonteCarlo": {...}}, ...}`); a base case file and the relative
/// paths of an inline base case are relative to `dir`. `name` stands for the file in errors;
/// their line and column are those of the study's RON rendering (`study_ron`).
pub fn load_study_value(
    value: &Value,
    dir: &Path,
    name: &str,
    overrides: &Overrides,
) -> Result<Study, StudyError> {
    let text = study_ron(value, name)?;
    load_study_text(text, name.to_string(), dir, overrides)
}

/// The RON text of a study given as a JSON value (what a study file holding it would say).
pub fn study_ron(value: &Value, name: &str) -> Result<String, StudyError> {
    let spec = StudyFile::deserialize(value).map_err(|e| StudyError::Invalid {
        file: name.to_string(),
        line: None,
        column: None,
        field: "<top level>".into(),
        message: format!("not a study: {e}"),
    })?;
    ron::ser::to_string_pretty(&spec, ron::ser::PrettyConfig::new().struct_names(true)).map_err(
        |e| StudyError::Invalid {
            file: name.to_string(),
            line: None,
            column: None,
            field: "<top level>".into(),
            message: format!("cannot be written as a study file: {e}"),
        },
    )
}

/// A study's results in memory.
#[derive(Clone, Debug)]
pub struct StudyData {
    /// The nominal run and the indexed runs (runs.csv and nominal.csv).
    pub table: ResultTable,
    /// Statistics, violations, feasibility, optimum and sensitivity (None for a shard).
    pub analysis: Option<Analysis>,
}

/// Runs a loaded study (or the shard `options.runs`) in memory: what [`crate::run_study`]
/// computes, without writing; with `cancel`, checked between chunks of runs, a cancellation
/// gives [`StudyError::Interrupted`].
pub fn run_study_in_memory(
    study: &Study,
    options: &RunOptions,
    progress: Option<&(dyn Fn() + Sync)>,
    cancel: Option<&AtomicBool>,
) -> Result<StudyData, StudyError> {
    options.check(study)?;
    let range = options.runs.clone().unwrap_or(0..study.len());
    let nominal = study.run_nominal_checked()?;
    let table = execute_table(study, &nominal, options.threads, range, progress, cancel)?;
    // the same geography as `run_study` (zones, launch site, surface), without the nominal
    // track (only the files and the map draw it)
    let analysis = match options.runs {
        Some(_) => None,
        None => {
            let geo = crate::study_geo::StudyGeo::prepare(study, &nominal, false)?;
            Some(crate::output::analyse_with(&study.spec, &table, Some(&geo)))
        }
    };
    Ok(StudyData { table, analysis })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_are_split_from_messages() {
        assert_eq!(
            split_location("a/b.ron:12:7: field `x` = -1: must be positive"),
            Some((
                "a/b.ron".to_string(),
                12,
                7,
                "field `x` = -1: must be positive".to_string()
            ))
        );
        assert_eq!(
            split_location("C:/x:y.ron:3:4: bad"),
            Some(("C:/x:y.ron".to_string(), 3, 4, "bad".to_string()))
        );
        assert_eq!(split_location("no location: 3:4"), None);
        assert_eq!(
            field_of_message("f:1:2: expected a number (field `stages[0].area_m2`)"),
            Some("stages[0].area_m2".to_string())
        );
    }
}
