//! The result table of a study (one row per run) and its lossless CSV form.
//!
//! runs.csv: a comment line `# edl_version=… git_revision=… seed=… input_hash=…`, then the
//! header `index, <parameters…>, <metrics…>, warnings, status, error` and one row per run in
//! index order (`warnings`: the number of warnings of the run's summary).
//! Numbers are written in the shortest form that reads back to the same bits (Ryū, e.g.
//! `14.62`, `1e-7`, `31000.0`), so that reading the file back gives the same bits: this is what makes `edl study merge` exact. An absent metric
//! (a failed run, or a value the summary left null) is an empty cell. `status` is `ok`,
//! `invalid` (the overridden case did not validate) or `failed` (the simulation failed);
//! `error` holds the message. No cell ever holds a non-finite number: writing one is an error
//! ([`write_rows_csv`]), and so is reading one back ([`read_rows_csv`], which also checks the
//! index, the statuses and that only `ok` rows hold metric values).
//!
//! A string parameter (a `Choice` of strings) is written as its string, e.g.
//! `soundings/a.txt`, and read back to its position among the parameter's strings
//! ([`ResultTable::labels`]); reading nominal.csv may add the base case's string to them (it
//! is the last label when it is not among the Choice's values), reading runs.csv may not.
//!
//! Metric columns: the nominal run's metrics in summary order, then any metric that only other
//! runs produced, sorted by name (a pure function of the set of names, so shards agree).
//!
//! The table keeps its runs compactly ([`crate::columns`]): a [`Row`] is a view of one run,
//! built on demand. A study fills the table as its runs complete ([`TableBuilder`], fed by
//! [`Schema::compact`] on the workers). runs.csv is written when the table is complete, not
//! while the runs complete: its header holds every metric any run produced, known only after
//! the last run. It is streamed to the file in batches of rows formatted in parallel, so the
//! text of the whole file is never held in memory.

use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use rayon::prelude::*;

pub use crate::columns::{ABSENT, CompactRun, Schema, Status, is_absent};

use crate::columns::Runs;
use crate::error::StudyError;
use crate::finite::WriteError;
use crate::merge_error::{MergeError, RowProblem};
use crate::metrics::Metric;
use crate::sim::RunFailure;
use crate::study::{Outcome, RunRecord};

/// One row of the table: a view of one run.
#[derive(Clone, Copy)]
pub struct Row<'a> {
    /// Run index.
    pub index: usize,
    /// Parameter values.
    pub inputs: &'a [f64],
    /// Number of warnings of the run.
    pub warnings: usize,
    /// `ok`, `invalid` or `failed`.
    pub status: Status,
    /// Error message (empty when ok).
    pub error: &'a str,
    runs: &'a Runs,
    position: usize,
}

impl<'a> Row<'a> {
    fn of(runs: &'a Runs, position: usize) -> Self {
        Row {
            index: runs.index(position),
            inputs: runs.inputs(position),
            warnings: runs.warnings(position),
            status: runs.status(position),
            error: runs.error(position),
            runs,
            position,
        }
    }

    /// Whether the run finished.
    pub fn is_ok(&self) -> bool {
        self.status == Status::Ok
    }

    /// The value of metric `k` (None: absent).
    pub fn value(&self, k: usize) -> Option<f64> {
        (k < self.runs.metrics())
            .then(|| self.runs.cell(self.position, k))
            .filter(|x| !is_absent(*x))
    }

    /// The values of every metric, in column order (None: absent).
    pub fn values(&self) -> impl Iterator<Item = Option<f64>> + 'a {
        let (runs, position) = (self.runs, self.position);
        (0..runs.metrics()).map(move |k| Some(runs.cell(position, k)).filter(|x| !is_absent(*x)))
    }
}

impl std::fmt::Debug for Row<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Row")
            .field("index", &self.index)
            .field("inputs", &self.inputs)
            .field("values", &self.values().collect::<Vec<_>>())
            .field("warnings", &self.warnings)
            .field("status", &self.status)
            .field("error", &self.error)
            .finish()
    }
}

/// Results of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultTable {
    /// Parameter (column) names.
    pub parameters: Vec<String>,
    /// For each parameter, its strings if it is string-valued (inputs are positions in the
    /// list), None for a numeric one ([`crate::study::Parameter::labels`]).
    pub labels: Vec<Option<Vec<String>>>,
    /// Metric (column) names.
    pub metrics: Vec<String>,
    /// Whether each metric is a pass/fail check.
    pub checks: Vec<bool>,
    /// The nominal run (one row).
    nominal: Runs,
    /// The indexed runs, in index order.
    runs: Runs,
}

/// Formats a number in shortest round-trip form (Ryū; non-finite values as Rust prints them:
/// the writers refuse them before they get here).
pub fn num(x: f64) -> String {
    fmt_num(&mut ryu::Buffer::new(), x).to_string()
}

fn fmt_num(buf: &mut ryu::Buffer, x: f64) -> &str {
    if x.is_finite() {
        buf.format_finite(x)
    } else if x.is_nan() {
        "NaN"
    } else if x > 0.0 {
        "inf"
    } else {
        "-inf"
    }
}

/// A table filled run by run, in index order (see the module docs).
#[derive(Debug)]
pub struct TableBuilder {
    parameters: Vec<String>,
    metrics: Vec<String>,
    checks: Vec<bool>,
    /// The number of the schema's (the nominal's) metrics; extra metrics follow.
    schema_width: usize,
    /// The column of each extra metric.
    extra: HashMap<String, usize>,
    capacity: usize,
    nominal: Runs,
    runs: Runs,
}

impl TableBuilder {
    /// An empty table with the columns of `schema` (the nominal run's, [`Schema::of`]) and
    /// room for `capacity` runs (a study knows how many: nothing is reallocated).
    pub fn new(
        parameters: Vec<String>,
        schema: &Schema,
        nominal: &RunRecord,
        capacity: usize,
    ) -> Self {
        let width = schema.names().len();
        let mut nominal_runs = Runs::with_capacity(parameters.len(), width, 1);
        nominal_runs.push(&schema.compact(nominal));
        TableBuilder {
            runs: Runs::with_capacity(parameters.len(), width, capacity),
            nominal: nominal_runs,
            metrics: schema.names().to_vec(),
            checks: schema.checks().to_vec(),
            schema_width: width,
            extra: HashMap::new(),
            capacity,
            parameters,
        }
    }

    /// Appends the next run (runs come in index order).
    pub fn push(&mut self, run: &CompactRun) {
        self.runs.push(run);
        for m in &run.extras {
            let k = match self.extra.get(m.name.as_str()) {
                Some(&k) => k,
                None => {
                    let k = self.metrics.len();
                    self.metrics.push(m.name.clone());
                    self.checks.push(false);
                    self.runs.add_column(self.capacity);
                    self.nominal.add_column(1);
                    self.extra.insert(m.name.clone(), k);
                    k
                }
            };
            self.checks[k] |= m.is_check;
            self.runs.set_last(k, m.value);
        }
    }

    /// The complete table: the extra metrics' columns ordered by name.
    pub fn finish(mut self) -> ResultTable {
        let start = self.schema_width;
        let mut order: Vec<usize> = (0..self.metrics.len() - start).collect();
        order.sort_by(|&a, &b| self.metrics[start + a].cmp(&self.metrics[start + b]));
        let metrics: Vec<String> = order
            .iter()
            .map(|&j| self.metrics[start + j].clone())
            .collect();
        let checks: Vec<bool> = order.iter().map(|&j| self.checks[start + j]).collect();
        self.metrics.truncate(start);
        self.metrics.extend(metrics);
        self.checks.truncate(start);
        self.checks.extend(checks);
        self.runs.reorder_columns(start, &order);
        self.nominal.reorder_columns(start, &order);
        ResultTable {
            labels: vec![None; self.parameters.len()],
            parameters: self.parameters,
            metrics: self.metrics,
            checks: self.checks,
            nominal: self.nominal,
            runs: self.runs,
        }
    }
}

impl ResultTable {
    /// Builds the table from the nominal run and the indexed runs (in index order).
    pub fn build(parameters: Vec<String>, nominal: &RunRecord, records: &[RunRecord]) -> Self {
        let schema = Schema::of(nominal);
        let mut builder = TableBuilder::new(parameters, &schema, nominal, records.len());
        for r in records {
            builder.push(&schema.compact(r));
        }
        builder.finish()
    }

    /// The same table with the strings of its string-valued parameters (one entry per
    /// parameter; a list of another length leaves every parameter numeric).
    pub fn with_labels(mut self, labels: Vec<Option<Vec<String>>>) -> Self {
        if labels.len() == self.parameters.len() {
            self.labels = labels;
        }
        self
    }

    /// Number of indexed runs.
    pub fn len(&self) -> usize {
        self.runs.len()
    }

    /// Whether the table has no indexed run.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The indexed run at `position` (0-based, in index order).
    ///
    /// # Panics
    /// When `position >= len()`.
    pub fn row(&self, position: usize) -> Row<'_> {
        Row::of(&self.runs, position)
    }

    /// The indexed runs, in index order.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = Row<'_>> + '_ {
        (0..self.len()).map(|i| self.row(i))
    }

    /// The nominal run.
    pub fn nominal(&self) -> Row<'_> {
        Row::of(&self.nominal, 0)
    }

    /// Metric `k` of every indexed run, in index order ([`ABSENT`] where a run has none).
    /// Borrowed from memory, or read from the scratch file of a large table ([`crate::cells`]).
    pub fn column(&self, k: usize) -> Cow<'_, [f64]> {
        self.runs.column(k)
    }

    /// The heap bytes the indexed runs hold (the memory that grows with the number of runs).
    pub fn heap_bytes(&self) -> usize {
        self.runs.heap_bytes()
    }

    /// Whether parameter `j` is string-valued.
    pub fn is_text(&self, j: usize) -> bool {
        self.labels.get(j).is_some_and(Option::is_some)
    }

    /// The text of input `x` of parameter `j`: its string for a string parameter, else None.
    pub fn label(&self, j: usize, x: f64) -> Option<&str> {
        let labels = self.labels.get(j)?.as_ref()?;
        if x >= 0.0 && x.fract() == 0.0 {
            labels.get(x as usize).map(String::as_str)
        } else {
            None
        }
    }

    /// Column index of a metric.
    pub fn metric_index(&self, name: &str) -> Option<usize> {
        self.metrics.iter().position(|m| m == name)
    }

    /// The present values of metric `k` over the completed indexed runs.
    pub fn metric_values(&self, k: usize) -> Vec<f64> {
        self.column(k)
            .iter()
            .zip(self.rows())
            .filter(|(x, r)| r.is_ok() && !is_absent(**x))
            .map(|(x, _)| *x)
            .collect()
    }
}

/// Which rows of a table a results CSV holds.
#[derive(Clone, Copy, Debug)]
pub enum RowSet<'a> {
    /// Every indexed run (runs.csv).
    All,
    /// The nominal run, indexed `nominal` (nominal.csv).
    Nominal,
    /// The indexed runs at these positions (a grid's feasible.csv).
    Positions(&'a [usize]),
}

impl RowSet<'_> {
    fn len(&self, table: &ResultTable) -> usize {
        match self {
            RowSet::All => table.len(),
            RowSet::Nominal => 1,
            RowSet::Positions(p) => p.len(),
        }
    }

    fn get<'t>(&self, table: &'t ResultTable, i: usize) -> Row<'t> {
        match self {
            RowSet::All => table.row(i),
            RowSet::Nominal => table.nominal(),
            RowSet::Positions(p) => table.row(p[i]),
        }
    }
}

/// Rows formatted per block by one task of [`write_rows_csv`] (blocks are concatenated in
/// order: the bytes do not depend on the number of threads).
const CSV_ROWS_PER_BLOCK: usize = 256;

/// Blocks formatted before they are written out: the text held at once is that of
/// `CSV_BLOCKS_PER_BATCH * CSV_ROWS_PER_BLOCK` rows, whatever the number of runs.
const CSV_BLOCKS_PER_BATCH: usize = 32;

/// Writes `rows` of `table` as CSV into `out` (header: index, parameters, metrics, warnings,
/// status, error; the nominal run is indexed `nominal`). A non-finite input or metric is
/// refused with an error naming the run and the column (the first such run in row order).
/// Blocks of `CSV_ROWS_PER_BLOCK` rows are formatted in parallel on the current rayon pool
/// and written in order, a batch of blocks at a time.
pub fn write_rows_csv(
    out: &mut dyn std::io::Write,
    provenance_line: &str,
    table: &ResultTable,
    rows: RowSet<'_>,
) -> Result<(), WriteError> {
    let mut header = vec!["index".to_string()];
    header.extend(table.parameters.iter().cloned());
    header.extend(table.metrics.iter().cloned());
    header.push("warnings".into());
    header.push("status".into());
    header.push("error".into());
    let mut head = Vec::new();
    head.extend_from_slice(format!("# {provenance_line}\n").as_bytes());
    {
        let mut w = csv::Writer::from_writer(&mut head);
        w.write_record(&header).map_err(csv_io)?;
        w.flush().map_err(WriteError::Io)?;
    }
    out.write_all(&head).map_err(WriteError::Io)?;
    let index_label = matches!(rows, RowSet::Nominal).then_some("nominal");
    let n = rows.len(table);
    let batch = CSV_ROWS_PER_BLOCK * CSV_BLOCKS_PER_BATCH;
    for start in (0..n).step_by(batch) {
        let end = n.min(start + batch);
        let blocks: Vec<Result<Vec<u8>, WriteError>> = (start..end)
            .step_by(CSV_ROWS_PER_BLOCK)
            .collect::<Vec<usize>>()
            .into_par_iter()
            .map(|from| {
                let to = end.min(from + CSV_ROWS_PER_BLOCK);
                let block = (from..to).map(|i| rows.get(table, i));
                csv_block(block, &header, &table.labels, index_label)
            })
            .collect();
        for block in blocks {
            out.write_all(&block?).map_err(WriteError::Io)?;
        }
    }
    Ok(())
}

fn csv_io(e: csv::Error) -> WriteError {
    WriteError::Io(e.into())
}

/// The CSV records of `rows` (no header) for [`write_rows_csv`].
fn csv_block<'t>(
    rows: impl Iterator<Item = Row<'t>>,
    header: &[String],
    labels: &[Option<Vec<String>>],
    index_label: Option<&str>,
) -> Result<Vec<u8>, WriteError> {
    let mut out = Vec::new();
    {
        let mut w = csv::Writer::from_writer(&mut out);
        let mut buf = String::new();
        let mut number = ryu::Buffer::new();
        for r in rows {
            buf.clear();
            match index_label {
                Some(label) => buf.push_str(label),
                None => {
                    let _ = write!(buf, "{}", r.index);
                }
            }
            w.write_field(&buf).map_err(csv_io)?;
            let cells = r.inputs.iter().copied().map(Some).chain(r.values());
            for (c, v) in cells.enumerate() {
                let column = || header.get(c + 1).map_or("?", String::as_str);
                if let (Some(Some(strings)), Some(x)) = (labels.get(c), v) {
                    let text = (x >= 0.0 && x.fract() == 0.0)
                        .then(|| strings.get(x as usize))
                        .flatten()
                        .ok_or_else(|| {
                            WriteError::NotFinite(format!(
                                "run {}: `{}` holds string number {} of {}",
                                r.index,
                                column(),
                                edl_core::limits::format_number(x),
                                strings.len()
                            ))
                        })?;
                    w.write_field(text).map_err(csv_io)?;
                    continue;
                }
                match v {
                    Some(x) if !x.is_finite() => {
                        return Err(WriteError::NotFinite(format!(
                            "run {}: `{}` is {}: a non-finite number is never written",
                            r.index,
                            column(),
                            edl_core::limits::format_number(x)
                        )));
                    }
                    Some(x) => w.write_field(number.format_finite(x)).map_err(csv_io)?,
                    None => w.write_field("").map_err(csv_io)?,
                }
            }
            buf.clear();
            let _ = write!(buf, "{}", r.warnings);
            w.write_field(&buf).map_err(csv_io)?;
            w.write_field(r.status.as_str()).map_err(csv_io)?;
            w.write_field(r.error).map_err(csv_io)?;
            w.write_record(std::iter::empty::<&[u8]>())
                .map_err(csv_io)?;
        }
        w.flush().map_err(WriteError::Io)?;
    }
    Ok(out)
}

/// The `key=value` pairs of a CSV file's first line (`# edl_version=… input_hash=…`), or an
/// empty list if it has no such line.
pub fn provenance_pairs(text: &str) -> Vec<(String, String)> {
    text.lines()
        .next()
        .and_then(|l| l.strip_prefix('#'))
        .map(|l| {
            l.split_whitespace()
                .filter_map(|kv| kv.split_once('='))
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect()
        })
        .unwrap_or_default()
}

/// Reads a runs.csv (or nominal.csv) back into run records. `parameters` are the parameter
/// columns expected after `index`; `checks` names the metrics that are pass/fail checks.
/// Every cell is verified: the index is a run number (`nominal` in nominal.csv), numbers parse
/// and are finite, `warnings` is a count, the status is `ok`, `invalid` or `failed`, and only
/// an `ok` row holds metric values (a failed run with values has been edited).
///
/// `labels` holds the strings of each string parameter (None for a numeric one); with
/// `extend`, a string not among them is appended (nominal.csv: the base case's own string),
/// without it, such a string is an error.
pub fn read_rows_csv(
    path: &Path,
    parameters: &[String],
    labels: &mut [Option<Vec<String>>],
    extend: bool,
    checks: &[String],
) -> Result<Vec<RunRecord>, StudyError> {
    let csv_error = |source: csv::Error| MergeError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(csv_error)?;
    let header: Vec<String> = reader
        .headers()
        .map_err(csv_error)?
        .iter()
        .map(str::to_string)
        .collect();
    let p = parameters.len();
    let n = header.len();
    if n < p + 4
        || header[0] != "index"
        || header[1..=p] != *parameters
        || header[n - 3] != "warnings"
        || header[n - 2] != "status"
        || header[n - 1] != "error"
    {
        return Err(MergeError::Header {
            path: path.to_path_buf(),
            parameters: parameters.to_vec(),
        }
        .into());
    }
    let metric_names = &header[p + 1..n - 3];
    let mut records = Vec::new();
    for (line, rec) in reader.records().enumerate() {
        let rec = rec.map_err(csv_error)?;
        let row = |problem: RowProblem| -> StudyError {
            MergeError::Row {
                path: path.to_path_buf(),
                row: line + 1,
                problem,
            }
            .into()
        };
        if rec.len() != n {
            return Err(row(RowProblem::Cells {
                found: rec.len(),
                expected: n,
            }));
        }
        let field = |i: usize| rec.get(i).unwrap_or("");
        let parse = |c: usize| {
            let s = field(c);
            match s.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(_) => Err(row(RowProblem::NotFinite {
                    column: header[c].clone(),
                    text: s.to_string(),
                })),
                Err(_) => Err(row(RowProblem::NotANumber {
                    column: header[c].clone(),
                    text: s.to_string(),
                })),
            }
        };
        let index = match field(0) {
            "nominal" => 0,
            s => s.parse::<usize>().map_err(|_| {
                row(RowProblem::Index {
                    text: s.to_string(),
                })
            })?,
        };
        let mut inputs = Vec::with_capacity(p);
        for (c, name) in header.iter().enumerate().take(p + 1).skip(1) {
            match labels.get_mut(c - 1) {
                Some(Some(strings)) => {
                    let s = field(c);
                    let k = match strings.iter().position(|t| t == s) {
                        Some(k) => k,
                        None if extend => {
                            strings.push(s.to_string());
                            strings.len() - 1
                        }
                        None => {
                            return Err(row(RowProblem::NotAChoice {
                                column: name.clone(),
                                text: s.to_string(),
                            }));
                        }
                    };
                    inputs.push(k as f64);
                }
                _ => inputs.push(parse(c)?),
            }
        }
        let warnings = field(n - 3).parse::<usize>().map_err(|_| {
            row(RowProblem::Warnings {
                text: field(n - 3).to_string(),
            })
        })?;
        let status = field(n - 2);
        let error = field(n - 1).to_string();
        let mut metrics = Vec::new();
        for (k, name) in metric_names.iter().enumerate() {
            if !field(p + 1 + k).is_empty() {
                metrics.push(Metric {
                    name: name.clone(),
                    value: parse(p + 1 + k)?,
                    is_check: checks.contains(name),
                });
            }
        }
        if status != "ok" && !metrics.is_empty() {
            return Err(row(RowProblem::MetricsOfFailedRun {
                status: status.to_string(),
            }));
        }
        if status == "ok" && !error.is_empty() {
            return Err(row(RowProblem::ErrorOfOkRun));
        }
        let outcome = match status {
            "ok" => Outcome::Ok(metrics),
            "invalid" => Outcome::Failed(RunFailure::Invalid(error)),
            "failed" => Outcome::Failed(RunFailure::Failed(error)),
            other => {
                return Err(row(RowProblem::Status {
                    status: other.to_string(),
                }));
            }
        };
        records.push(RunRecord {
            index,
            inputs,
            outcome,
            warnings,
        });
    }
    Ok(records)
}
