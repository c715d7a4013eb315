//! The compact storage of a study's runs: what a table keeps per run, and nothing else.
//!
//! A run's summary flattens to about 150 named metrics ([`crate::metrics`]); carrying the
//! names with every run cost about 18 KB per run. A study keeps instead, per run, its index,
//! its inputs (row-major, one `f64` per parameter), one `f64` per metric in a column per metric
//! (in memory, or for a large study in a scratch file: [`crate::cells`]), its warning count
//! (`u32`) and its [`Status`] (one byte); the error message only for a run that failed. The metric names are decided once, from the nominal run ([`Schema`]): each
//! run is reduced to its values in that order on the worker that ran it
//! ([`Schema::compact`]), before it joins the table, so the names of a run never outlive it.
//!
//! An absent metric (a failed run, a value the summary left null, a metric the run did not
//! produce) is the NaN [`ABSENT`], recognised by its bits: metrics are finite (the flattening
//! drops non-finite numbers and runs.csv never holds one), and any other NaN or infinity that
//! reaches a table stays a non-finite value, refused when runs.csv is written. So a cell costs
//! 8 bytes, with no `Option` beside it.
//!
//! A metric that the nominal run does not produce (an *extra* metric: a stage the nominal
//! never deploys, say) arrives with its name ([`CompactRun::extras`]); the table gives it a
//! column when it first appears (absent in the runs before) and the columns of extra metrics
//! are ordered by name when the table is complete, which keeps the rule of [`crate::table`]:
//! the nominal's metrics in summary order, then the others sorted by name.

use std::borrow::Cow;
use std::collections::HashMap;

use crate::cells::MetricCells;

use crate::metrics::Metric;
use crate::sim::RunFailure;
use crate::study::{Outcome, RunRecord};

/// The cell of an absent metric: a quiet NaN with a payload no arithmetic produces.
pub const ABSENT: f64 = f64::from_bits(ABSENT_BITS);
const ABSENT_BITS: u64 = 0x7ff8_0000_ab5e_0000;

/// Whether a cell is [`ABSENT`] (by its bits: another NaN is a value, and is refused on writing).
pub fn is_absent(x: f64) -> bool {
    x.to_bits() == ABSENT_BITS
}

/// How a run ended (runs.csv's `status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    /// The run finished.
    Ok,
    /// The overridden case did not validate.
    Invalid,
    /// The simulation failed.
    Failed,
}

impl Status {
    /// The word written in runs.csv: `ok`, `invalid` or `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Invalid => "invalid",
            Status::Failed => "failed",
        }
    }

    fn of(failure: &RunFailure) -> Self {
        match failure {
            RunFailure::Invalid(_) => Status::Invalid,
            RunFailure::Failed(_) => Status::Failed,
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The metric columns decided from the nominal run: its metric names in summary order (a
/// name listed twice keeps its first place) and which are pass/fail checks.
#[derive(Clone, Debug, Default)]
pub struct Schema {
    names: Vec<String>,
    checks: Vec<bool>,
    column: HashMap<String, usize>,
}

/// One run reduced to the schema (what [`Schema::compact`] gives the table).
#[derive(Clone, Debug, PartialEq)]
pub struct CompactRun {
    /// Run index.
    pub index: usize,
    /// Parameter values, in parameter order.
    pub inputs: Vec<f64>,
    /// The value of each schema metric ([`ABSENT`] when the run did not produce it).
    pub values: Vec<f64>,
    /// The metrics the schema does not know, in the run's order.
    pub extras: Vec<Metric>,
    /// Number of warnings.
    pub warnings: usize,
    /// None when the run finished, else why not.
    pub failure: Option<RunFailure>,
}

impl Schema {
    /// The schema of a nominal run (empty when it failed: every metric is then an extra).
    pub fn of(nominal: &RunRecord) -> Self {
        let mut schema = Schema::default();
        if let Outcome::Ok(metrics) = &nominal.outcome {
            for m in metrics {
                if !schema.column.contains_key(&m.name) {
                    schema.column.insert(m.name.clone(), schema.names.len());
                    schema.names.push(m.name.clone());
                    schema.checks.push(m.is_check);
                }
            }
        }
        schema
    }

    /// The metric names, in column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Whether each metric is a pass/fail check.
    pub fn checks(&self) -> &[bool] {
        &self.checks
    }

    /// `record` reduced to the schema's columns. A metric listed twice by the run keeps its
    /// last value.
    pub fn compact(&self, record: &RunRecord) -> CompactRun {
        let mut values = vec![ABSENT; self.names.len()];
        let mut extras = Vec::new();
        let failure = match &record.outcome {
            Outcome::Ok(metrics) => {
                for (position, m) in metrics.iter().enumerate() {
                    // Runs usually list their metrics in the nominal's order: try that first.
                    let c = match self.names.get(position) {
                        Some(n) if *n == m.name => Some(position),
                        _ => self.column.get(m.name.as_str()).copied(),
                    };
                    match c {
                        Some(c) => values[c] = m.value,
                        None => extras.push(m.clone()),
                    }
                }
                None
            }
            Outcome::Failed(f) => Some(f.clone()),
        };
        CompactRun {
            index: record.index,
            inputs: record.inputs.clone(),
            values,
            extras,
            warnings: record.warnings,
            failure,
        }
    }

    /// Run `index` with `inputs` reduced to the schema's columns from the metrics `run` (given
    /// the inputs) hands to its visitor (in any order) and the warning count it returns, or its
    /// failure: the [`Schema::compact`] of the record [`crate::study::Study`] makes of the run,
    /// without a `String` per metric nor a summary value
    /// ([`crate::sim::Simulator::run_metrics`]).
    pub fn compact_metrics(
        &self,
        index: usize,
        inputs: Vec<f64>,
        run: impl FnOnce(&[f64], &mut dyn FnMut(&str, f64, bool)) -> Result<usize, RunFailure>,
    ) -> CompactRun {
        let mut values = vec![ABSENT; self.names.len()];
        let mut extras = Vec::new();
        let mut position = 0;
        let result = run(&inputs, &mut |name, value, is_check| {
            // As in `compact`: the nominal's order first, then by name.
            let c = match self.names.get(position) {
                Some(n) if n == name => Some(position),
                _ => self.column.get(name).copied(),
            };
            match c {
                Some(c) => {
                    values[c] = value;
                    position = c + 1;
                }
                None => extras.push(Metric {
                    name: name.to_string(),
                    value,
                    is_check,
                }),
            }
        });
        let (warnings, failure) = match result {
            Ok(warnings) => (warnings, None),
            Err(f) => {
                // a failed run has no metrics (a visitor may have been called before the failure)
                values.fill(ABSENT);
                extras.clear();
                (0, Some(f))
            }
        };
        CompactRun {
            index,
            inputs,
            values,
            extras,
            warnings,
            failure,
        }
    }
}

/// The runs of a table: the storage described in the module docs.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Runs {
    /// Number of parameters (the stride of `inputs`).
    width: usize,
    index: Vec<usize>,
    inputs: Vec<f64>,
    /// One column per metric (in memory, or in a scratch file for a large table).
    cells: MetricCells,
    warnings: Vec<u32>,
    status: Vec<Status>,
    /// (row position, message) of the runs that did not finish, by position.
    errors: Vec<(usize, Box<str>)>,
}

impl Runs {
    /// Empty storage for `capacity` runs of `width` parameters and `metrics` metric columns.
    pub(crate) fn with_capacity(width: usize, metrics: usize, capacity: usize) -> Self {
        Runs {
            width,
            index: Vec::with_capacity(capacity),
            inputs: Vec::with_capacity(capacity.saturating_mul(width)),
            cells: MetricCells::with_capacity(metrics, capacity),
            warnings: Vec::with_capacity(capacity),
            status: Vec::with_capacity(capacity),
            errors: Vec::new(),
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.index.len()
    }

    /// Appends a run: `values` fill the first columns, every other column gets [`ABSENT`]
    /// (the caller then sets the cells of the run's extra metrics, [`Runs::set_last`]).
    pub(crate) fn push(&mut self, run: &CompactRun) {
        let position = self.len();
        self.index.push(run.index);
        // Exactly `width` inputs (a missing one is absent, and refused when written).
        let inputs = run.inputs.iter().copied().chain(std::iter::repeat(ABSENT));
        self.inputs.extend(inputs.take(self.width));
        self.cells.push(&run.values);
        self.warnings
            .push(u32::try_from(run.warnings).unwrap_or(u32::MAX));
        match &run.failure {
            None => self.status.push(Status::Ok),
            Some(f) => {
                self.status.push(Status::of(f));
                self.errors.push((position, f.message().into()));
            }
        }
    }

    /// Adds a metric column, absent in every run so far, with room for `capacity` runs.
    pub(crate) fn add_column(&mut self, capacity: usize) {
        self.cells.add_column(capacity);
    }

    /// Sets metric `k` of the last run.
    pub(crate) fn set_last(&mut self, k: usize, value: f64) {
        self.cells.set_last(k, value);
    }

    /// Reorders the metric columns from `start` on: column `start + j` becomes the one at
    /// `start + order[j]` before.
    pub(crate) fn reorder_columns(&mut self, start: usize, order: &[usize]) {
        self.cells.reorder(start, order);
    }

    pub(crate) fn index(&self, position: usize) -> usize {
        self.index[position]
    }

    pub(crate) fn inputs(&self, position: usize) -> &[f64] {
        &self.inputs[position * self.width..(position + 1) * self.width]
    }

    pub(crate) fn cell(&self, position: usize, k: usize) -> f64 {
        self.cells.cell(position, k)
    }

    pub(crate) fn column(&self, k: usize) -> Cow<'_, [f64]> {
        self.cells.column(k)
    }

    pub(crate) fn metrics(&self) -> usize {
        self.cells.metrics()
    }

    pub(crate) fn warnings(&self, position: usize) -> usize {
        self.warnings[position] as usize
    }

    pub(crate) fn status(&self, position: usize) -> Status {
        self.status[position]
    }

    pub(crate) fn error(&self, position: usize) -> &str {
        self.errors
            .binary_search_by_key(&position, |(p, _)| *p)
            .map_or("", |i| &self.errors[i].1)
    }

    /// The heap bytes held (capacities, not lengths: what the allocator gave).
    pub(crate) fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.index.capacity() * size_of::<usize>()
            + self.inputs.capacity() * size_of::<f64>()
            + self.cells.heap_bytes()
            + self.warnings.capacity() * size_of::<u32>()
            + self.status.capacity() * size_of::<Status>()
            + self.errors.capacity() * size_of::<(usize, Box<str>)>()
            + self.errors.iter().map(|(_, m)| m.len()).sum::<usize>()
    }
}
