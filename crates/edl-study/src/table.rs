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

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::path::Path;

use rayon::prelude::*;

use crate::error::StudyError;
use crate::merge_error::{MergeError, RowProblem};
use crate::metrics::Metric;
use crate::sim::RunFailure;
use crate::study::{Outcome, RunRecord};

/// One row of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Run index.
    pub index: usize,
    /// Parameter values.
    pub inputs: Vec<f64>,
    /// Metric values (None: absent).
    pub values: Vec<Option<f64>>,
    /// Number of warnings of the run.
    pub warnings: usize,
    /// `ok`, `invalid` or `failed`.
    pub status: String,
    /// Error message (empty when ok).
    pub error: String,
}

impl Row {
    /// Whether the run finished.
    pub fn is_ok(&self) -> bool {
        self.status == "ok"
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
    /// The nominal run.
    pub nominal: Row,
    /// The indexed runs, in index order.
    pub rows: Vec<Row>,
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

fn to_row(record: &RunRecord, names: &[String], column: &HashMap<&str, usize>) -> Row {
    let mut values = vec![None; names.len()];
    let (status, error) = match &record.outcome {
        Outcome::Ok(metrics) => {
            for (position, m) in metrics.iter().enumerate() {
                // Runs usually list their metrics in the nominal's order: try that first.
                let c = match names.get(position) {
                    Some(n) if *n == m.name => Some(position),
                    _ => column.get(m.name.as_str()).copied(),
                };
                if let Some(c) = c {
                    values[c] = Some(m.value);
                }
            }
            ("ok".to_string(), String::new())
        }
        Outcome::Failed(f) => (f.status().to_string(), f.message().to_string()),
    };
    Row {
        index: record.index,
        inputs: record.inputs.clone(),
        values,
        warnings: record.warnings,
        status,
        error,
    }
}

impl ResultTable {
    /// Builds the table from the nominal run and the indexed runs (in index order).
    pub fn build(parameters: Vec<String>, nominal: &RunRecord, records: &[RunRecord]) -> Self {
        let mut metrics: Vec<String> = Vec::new();
        let mut checks: Vec<bool> = Vec::new();
        let mut seen: HashMap<String, usize> = HashMap::new();
        if let Outcome::Ok(ms) = &nominal.outcome {
            for m in ms {
                if !seen.contains_key(&m.name) {
                    seen.insert(m.name.clone(), metrics.len());
                    metrics.push(m.name.clone());
                    checks.push(m.is_check);
                }
            }
        }
        let mut extra: BTreeMap<&str, bool> = BTreeMap::new();
        let nominal_count = metrics.len();
        for r in records {
            if let Outcome::Ok(ms) = &r.outcome {
                for (position, m) in ms.iter().enumerate() {
                    // Most runs list the nominal's metrics in its order: no lookup needed.
                    let known = (position < nominal_count && metrics[position] == m.name)
                        || seen.contains_key(&m.name);
                    if !known {
                        let e = extra.entry(m.name.as_str()).or_insert(false);
                        *e |= m.is_check;
                    }
                }
            }
        }
        for (name, check) in extra {
            metrics.push(name.to_string());
            checks.push(check);
        }
        let column: HashMap<&str, usize> = metrics
            .iter()
            .enumerate()
            .map(|(i, m)| (m.as_str(), i))
            .collect();
        let rows = records
            .par_iter()
            .map(|r| to_row(r, &metrics, &column))
            .collect();
        let nominal = to_row(nominal, &metrics, &column);
        Self {
            labels: vec![None; parameters.len()],
            parameters,
            metrics,
            checks,
            nominal,
            rows,
        }
    }

    /// The same table with the strings of its string-valued parameters (one entry per
    /// parameter; a list of another length leaves every parameter numeric).
    pub fn with_labels(mut self, labels: Vec<Option<Vec<String>>>) -> Self {
        if labels.len() == self.parameters.len() {
            self.labels = labels;
        }
        self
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
        self.rows
            .iter()
            .filter(|r| r.is_ok())
            .filter_map(|r| r.values[k])
            .collect()
    }
}

/// Rows formatted per block by one task of [`write_rows_csv`] (blocks are concatenated in
/// order: the bytes do not depend on the number of threads).
const CSV_ROWS_PER_BLOCK: usize = 256;

/// Writes rows as CSV (header: index, parameters, metrics, warnings, status, error). A
/// non-finite input or metric is refused with an error naming the run and the column (the
/// first such run in row order). Blocks of `CSV_ROWS_PER_BLOCK` rows are formatted in
/// parallel on the current rayon pool and joined in order.
pub fn write_rows_csv(
    provenance_line: &str,
    parameters: &[String],
    labels: &[Option<Vec<String>>],
    metrics: &[String],
    rows: &[&Row],
    index_label: Option<&str>,
) -> Result<Vec<u8>, String> {
    let mut header = vec!["index".to_string()];
    header.extend(parameters.iter().cloned());
    header.extend(metrics.iter().cloned());
    header.push("warnings".into());
    header.push("status".into());
    header.push("error".into());
    let mut out = Vec::new();
    out.extend_from_slice(format!("# {provenance_line}\n").as_bytes());
    {
        let mut w = csv::Writer::from_writer(&mut out);
        w.write_record(&header).map_err(|e| e.to_string())?;
        w.flush().map_err(|e| e.to_string())?;
    }
    let blocks: Vec<Result<Vec<u8>, String>> = rows
        .par_chunks(CSV_ROWS_PER_BLOCK)
        .map(|block| csv_block(block, &header, labels, index_label))
        .collect();
    for block in blocks {
        out.extend_from_slice(&block?);
    }
    Ok(out)
}

/// The CSV records of `rows` (no header) for [`write_rows_csv`].
fn csv_block(
    rows: &[&Row],
    header: &[String],
    labels: &[Option<Vec<String>>],
    index_label: Option<&str>,
) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut w = csv::Writer::from_writer(&mut out);
        let e = |e: csv::Error| e.to_string();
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
            w.write_field(&buf).map_err(e)?;
            let cells = r
                .inputs
                .iter()
                .map(Some)
                .chain(r.values.iter().map(Option::as_ref));
            for (c, v) in cells.enumerate() {
                if let (Some(Some(strings)), Some(&x)) = (labels.get(c), v) {
                    let text = (x >= 0.0 && x.fract() == 0.0)
                        .then(|| strings.get(x as usize))
                        .flatten()
                        .ok_or_else(|| {
                            format!(
                                "run {}: `{}` holds string number {} of {}",
                                r.index,
                                header.get(c + 1).map_or("?", String::as_str),
                                edl_core::limits::format_number(x),
                                strings.len()
                            )
                        })?;
                    w.write_field(text).map_err(e)?;
                    continue;
                }
                match v {
                    Some(&x) if !x.is_finite() => {
                        return Err(format!(
                            "run {}: `{}` is {}: a non-finite number is never written",
                            r.index,
                            header.get(c + 1).map_or("?", String::as_str),
                            edl_core::limits::format_number(x)
                        ));
                    }
                    Some(&x) => w.write_field(number.format_finite(x)).map_err(e)?,
                    None => w.write_field("").map_err(e)?,
                }
            }
            buf.clear();
            let _ = write!(buf, "{}", r.warnings);
            w.write_field(&buf).map_err(e)?;
            w.write_field(&r.status).map_err(e)?;
            w.write_field(&r.error).map_err(e)?;
            w.write_record(std::iter::empty::<&[u8]>()).map_err(e)?;
        }
        w.flush().map_err(|e| e.to_string())?;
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
