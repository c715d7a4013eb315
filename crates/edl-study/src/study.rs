//! A loaded study: the base case, the parameters, the sampler, and parallel execution.
//!
//! Runs are addressed by index `0..len()`. The inputs of run i are a pure function of the study
//! and i: for a grid, the mixed-radix digits of i (last axis fastest); for a Monte Carlo, the
//! uniforms drawn from run i's own generator, a PCG-64 (`rand_pcg::Pcg64`, XSL-RR 128/64) whose
//! 128-bit state and stream are built by SplitMix64 from (seed, i). No generator is shared
//! between runs, so results are bit-identical for any thread count and any execution order.
//! The nominal run (the base case unchanged) comes on top of the indexed runs.
//!
//! A string-valued parameter (a `Choice` of strings, [`crate::dist`]) is carried among the
//! numeric inputs as the position of its string in the parameter's [`Parameter::labels`]: the
//! Choice's values in order, then the base case's own string if it is not among them (the
//! nominal run's input). Its strings are written into the case by [`Parameter::apply`] and into
//! runs.csv as text. Every distinct string is checked once, when the study is built (the
//! simulator's [`Simulator::check_files`]: the case with that value is validated, its files
//! read), so a missing sounding fails `edl check`, not run 137.

use std::ops::Range;
use std::sync::Arc;

use rand::Rng;
use rand_pcg::Pcg64;
use rayon::prelude::*;
use serde_json::Value;

use crate::columns::{CompactRun, Schema};
use crate::dist::{
    Distribution, MAX_MAGNITUDE, Mode, cholesky_correlation, normal_cdf, normal_quantile, unit_open,
};
use crate::error::StudyError;
use crate::hash::splitmix64;
use crate::metrics::{Metric, flatten};
use crate::path::ParamPath;
use crate::sim::{RunFailure, Simulator};
use crate::spec::{Constraint, Dispersion, MAX_GRID_POINTS, MAX_RUNS, Method, StudyFile};

/// Runs per worker thread between two cancellation checks of [`Study::execute_until`]: each
/// chunk ends with a join of the pool, which costs at most about one run per thread, so 64
/// keeps that below 2 % of a study's time while a cancellation waits at most 64 run times.
pub const CANCEL_CHUNK_PER_THREAD: usize = 64;

/// One varied parameter.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// The path, as written in the study file (also the runs.csv column name).
    pub path: ParamPath,
    /// Its value in the base case (1 for a `[*]` scale factor).
    pub nominal: f64,
    /// For a `[*]` path: the list's values in the base case.
    base_list: Option<Vec<f64>>,
    /// For a string parameter: its strings (the input is a position in this list).
    labels: Option<Vec<String>>,
}

impl Parameter {
    /// Writes the value `x` of this parameter into `case` (a copy of the base case, possibly
    /// holding other values at this path from a previous run: the result does not depend on them).
    /// For a string parameter x is the position of the string in [`Parameter::labels`].
    pub fn apply(&self, case: &mut Value, x: f64) -> Result<(), crate::path::PathError> {
        if let Some(labels) = &self.labels {
            let text = self
                .label(x)
                .ok_or_else(|| crate::path::PathError::NotText {
                    path: self.path.as_str().to_string(),
                    found: format!(
                        "being set to string number {} of {}",
                        edl_core::limits::format_number(x),
                        labels.len()
                    ),
                    suggestions: Vec::new(),
                })?;
            return self.path.set_text(case, text);
        }
        match &self.base_list {
            Some(base) => self.path.set_scaled(case, base, x),
            None => self.path.set(case, x),
        }
    }

    /// For a string parameter: its strings, the Choice's values then, if it is not among
    /// them, the base case's string (None for a numeric parameter).
    pub fn labels(&self) -> Option<&[String]> {
        self.labels.as_deref()
    }

    /// For a string parameter: the string of input `x` (a position in [`Parameter::labels`]).
    pub fn label(&self, x: f64) -> Option<&str> {
        let labels = self.labels.as_ref()?;
        if x >= 0.0 && x.fract() == 0.0 {
            labels.get(x as usize).map(String::as_str)
        } else {
            None
        }
    }
}

#[derive(Clone, Debug)]
enum Sampler {
    Grid {
        values: Vec<Vec<f64>>,
    },
    MonteCarlo {
        seed: u64,
        runs: usize,
        draws: Vec<(Mode, Distribution)>,
        correlated: Vec<usize>,
        cholesky: Vec<Vec<f64>>,
    },
}

/// What one run produced.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The run finished; its metrics in summary order.
    Ok(Vec<Metric>),
    /// It did not.
    Failed(RunFailure),
}

/// One run: index, inputs, outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// Run index (0-based).
    pub index: usize,
    /// The values of the varied parameters, in parameter order.
    pub inputs: Vec<f64>,
    /// The result.
    pub outcome: Outcome,
    /// Number of warnings of the run (the summary's `warnings`; 0 for a failed run).
    pub warnings: usize,
}

/// A study ready to run.
#[derive(Debug, Clone)]
pub struct Study {
    /// The parsed study file.
    pub spec: StudyFile,
    /// The study file's text (hashed into the provenance, copied into the outputs).
    pub text: String,
    /// The study file's name, for messages.
    pub file: String,
    /// Command-line overrides applied to the base case (`budget.max_steps=50000`), for the
    /// report and shard.json (see [`crate::load::Overrides`]).
    pub overrides: Vec<String>,
    sim: Arc<dyn Simulator>,
    base: Value,
    params: Vec<Parameter>,
    sampler: Sampler,
}

fn invalid(study: &str, text: &str, field: String, path: &[&str], message: String) -> StudyError {
    let (line, column) =
        crate::error::locate_path(text, path).map_or((None, None), |(l, c)| (Some(l), Some(c)));
    StudyError::Invalid {
        file: study.to_string(),
        line,
        column,
        field,
        message,
    }
}

/// `name` in double quotes, as it is written in the study file (the needle that locates it).
fn quoted(name: &str) -> String {
    format!("\"{name}\"")
}

impl Study {
    /// Builds a study from its parsed file, the base case as a JSON value and its simulator.
    /// Every parameter path, distribution, axis, size and the correlation matrix are checked
    /// here, before anything is allocated or run; errors name the study file, the line and
    /// column, the field, the value and the allowed range.
    pub fn new(
        spec: StudyFile,
        text: String,
        file: String,
        sim: Arc<dyn Simulator>,
        base: Value,
    ) -> Result<Self, StudyError> {
        use edl_core::limits::format_number as fnum;
        let fail = |field: String, path: &[&str], message: String| {
            invalid(&file, &text, field, path, message)
        };
        let (list, param_names): (&str, Vec<String>) = match &spec.method {
            Method::Grid { axes } => ("axes", axes.iter().map(|a| a.parameter.clone()).collect()),
            Method::MonteCarlo { dispersions, .. } => (
                "dispersions",
                dispersions.iter().map(|d| d.parameter.clone()).collect(),
            ),
        };
        if param_names.is_empty() {
            return Err(fail(
                format!("method.{list}"),
                &["method", list],
                "at least one parameter must be varied".into(),
            ));
        }
        let mut params = Vec::new();
        for (k, name) in param_names.iter().enumerate() {
            let field = format!("method.{list}[{k}].parameter");
            let q = quoted(name);
            let at = ["method", list, q.as_str()];
            let path =
                ParamPath::parse(name).map_err(|e| fail(field.clone(), &at, e.to_string()))?;
            if let Method::MonteCarlo { dispersions, .. } = &spec.method {
                if let Some(d) = dispersions.get(k) {
                    let texts = check_choice(d).map_err(|(sub, m)| {
                        let sub_field = if sub == "mode" {
                            format!("method.dispersions[{k}].mode")
                        } else {
                            format!("method.dispersions[{k}].distribution.{sub}")
                        };
                        fail(sub_field, &["method", "dispersions", q.as_str(), sub], m)
                    })?;
                    if let Some(texts) = texts {
                        if params.iter().any(|p: &Parameter| p.path.as_str() == name) {
                            return Err(fail(field, &at, format!("`{name}` is varied twice")));
                        }
                        let quoted_values: Vec<String> = texts.iter().map(|t| quoted(t)).collect();
                        let param = text_parameter(&path, texts, &base, sim.as_ref()).map_err(
                            |(j, m)| match j {
                                Some(j) => fail(
                                    format!("method.dispersions[{k}].distribution.values[{j}]"),
                                    &[
                                        "method",
                                        "dispersions",
                                        q.as_str(),
                                        "values",
                                        quoted_values[j].as_str(),
                                    ],
                                    m,
                                ),
                                None => fail(field.clone(), &at, m),
                            },
                        )?;
                        params.push(param);
                        continue;
                    }
                }
            }
            let nominal = path
                .get(&base)
                .map_err(|e| fail(field.clone(), &at, e.to_string()))?;
            if params.iter().any(|p: &Parameter| p.path.as_str() == name) {
                return Err(fail(field, &at, format!("`{name}` is varied twice")));
            }
            // Setting the nominal value back must give a valid case (catches integer fields).
            let mut probe = base.clone();
            path.set(&mut probe, nominal)
                .map_err(|e| fail(field.clone(), &at, e.to_string()))?;
            sim.check(&probe).map_err(|e| {
                fail(
                    field.clone(),
                    &at,
                    format!("`{name}` cannot be set to a number: {}", e.message()),
                )
            })?;
            let base_list = path.list_values(&base);
            params.push(Parameter {
                path,
                nominal,
                base_list,
                labels: None,
            });
        }
        let sampler = match &spec.method {
            Method::Grid { axes } => {
                // Sizes first, with checked arithmetic: nothing is allocated past the budget.
                let mut total: Option<usize> = Some(1);
                let mut sizes = Vec::new();
                for (k, axis) in axes.iter().enumerate() {
                    let n = axis.values.count().map_err(|e| {
                        let q = quoted(&axis.parameter);
                        let sub = if e.field.is_empty() {
                            format!("method.axes[{k}].values")
                        } else {
                            format!("method.axes[{k}].values.{}", e.field)
                        };
                        fail(
                            sub,
                            &["method", "axes", q.as_str(), "values", e.field],
                            e.message,
                        )
                    })?;
                    total = total.and_then(|t| t.checked_mul(n));
                    sizes.push(fnum(n as f64));
                }
                if total.is_none_or(|t| t > MAX_GRID_POINTS) {
                    return Err(fail(
                        "method.axes".into(),
                        &["method", "axes"],
                        format!(
                            "the grid has {} points, more than the budget of {} (the product of the axis sizes)",
                            sizes.join(" × "),
                            fnum(MAX_GRID_POINTS as f64)
                        ),
                    ));
                }
                let mut values = Vec::new();
                for (k, axis) in axes.iter().enumerate() {
                    let v = axis.values.expand().map_err(|e| {
                        let q = quoted(&axis.parameter);
                        fail(
                            format!("method.axes[{k}].values"),
                            &["method", "axes", q.as_str(), "values", e.field],
                            e.message,
                        )
                    })?;
                    values.push(v);
                }
                Sampler::Grid { values }
            }
            Method::MonteCarlo {
                runs,
                seed,
                dispersions,
                correlation,
            } => {
                if *runs == 0 || *runs > MAX_RUNS {
                    return Err(fail(
                        "method.runs".into(),
                        &["method", "runs"],
                        format!(
                            "{} must lie in [1, {}] (the budget of runs of one study)",
                            fnum(*runs as f64),
                            fnum(MAX_RUNS as f64)
                        ),
                    ));
                }
                let mut draws = Vec::new();
                for (k, (d, p)) in dispersions.iter().zip(&params).enumerate() {
                    let q = quoted(&d.parameter);
                    d.distribution.validate().map_err(|(sub, m)| {
                        fail(
                            format!("method.dispersions[{k}].distribution.{sub}"),
                            &["method", "dispersions", q.as_str(), "distribution", sub],
                            m,
                        )
                    })?;
                    check_draws(p, d.mode, &d.distribution).map_err(|m| {
                        fail(
                            format!("method.dispersions[{k}].distribution"),
                            &["method", "dispersions", q.as_str(), "distribution"],
                            m,
                        )
                    })?;
                    draws.push((d.mode, d.distribution.clone()));
                }
                let (correlated, cholesky) = match correlation {
                    None => (Vec::new(), Vec::new()),
                    Some(c) => {
                        let mut idx = Vec::new();
                        for (k, name) in c.parameters.iter().enumerate() {
                            let field = format!("method.correlation.parameters[{k}]");
                            let q = quoted(name);
                            let at = ["method", "correlation", "parameters", q.as_str()];
                            let i = params
                                .iter()
                                .position(|p| p.path.as_str() == name)
                                .ok_or_else(|| {
                                    fail(
                                        field.clone(),
                                        &at,
                                        format!("`{name}` is not one of the dispersed parameters"),
                                    )
                                })?;
                            if idx.contains(&i) {
                                return Err(fail(field, &at, format!("`{name}` is listed twice")));
                            }
                            if matches!(dispersions[i].distribution, Distribution::Choice { .. }) {
                                return Err(fail(
                                    field,
                                    &at,
                                    format!(
                                        "`{name}` is dispersed by a Choice, which cannot be correlated (a Gaussian copula needs an ordered variable)"
                                    ),
                                ));
                            }
                            idx.push(i);
                        }
                        let at = ["method", "correlation", "matrix"];
                        if c.matrix.len() != idx.len() {
                            return Err(fail(
                                "method.correlation.matrix".into(),
                                &at,
                                format!("{} rows for {} parameters", c.matrix.len(), idx.len()),
                            ));
                        }
                        let l = cholesky_correlation(&c.matrix)
                            .map_err(|m| fail("method.correlation.matrix".into(), &at, m))?;
                        (idx, l)
                    }
                };
                Sampler::MonteCarlo {
                    seed: *seed,
                    runs: *runs,
                    draws,
                    correlated,
                    cholesky,
                }
            }
        };
        for (k, c) in spec.constraints.iter().enumerate() {
            if let Constraint::AtMost { metric, value } | Constraint::AtLeast { metric, value } = c
            {
                if !value.is_finite() {
                    let q = quoted(metric);
                    return Err(fail(
                        format!("constraints[{k}].value"),
                        &["constraints", q.as_str(), "value"],
                        format!("{} is not a finite number", fnum(*value)),
                    ));
                }
            }
        }
        Ok(Self {
            spec,
            text,
            file,
            overrides: Vec::new(),
            sim,
            base,
            params,
            sampler,
        })
    }

    /// Number of indexed runs (grid points or Monte Carlo runs; the nominal run not counted).
    pub fn len(&self) -> usize {
        match &self.sampler {
            Sampler::Grid { values } => values.iter().map(Vec::len).product(),
            Sampler::MonteCarlo { runs, .. } => *runs,
        }
    }

    /// Whether the study has no runs (never true for a validated study).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The varied parameters.
    pub fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    /// The simulator's name.
    pub fn simulator_name(&self) -> &'static str {
        self.sim.name()
    }

    /// The master seed (0 for grids).
    pub fn seed(&self) -> u64 {
        match self.sampler {
            Sampler::Grid { .. } => 0,
            Sampler::MonteCarlo { seed, .. } => seed,
        }
    }

    /// Whether this is a grid study.
    pub fn is_grid(&self) -> bool {
        matches!(self.sampler, Sampler::Grid { .. })
    }

    /// The base case as a JSON value.
    pub fn base(&self) -> &Value {
        &self.base
    }

    /// The inputs of run `index`.
    pub fn inputs(&self, index: usize) -> Vec<f64> {
        match &self.sampler {
            Sampler::Grid { values } => {
                let mut rest = index;
                let mut out = vec![0.0; values.len()];
                for (k, axis) in values.iter().enumerate().rev() {
                    out[k] = axis[rest % axis.len()];
                    rest /= axis.len();
                }
                out
            }
            Sampler::MonteCarlo {
                seed,
                draws,
                correlated,
                cholesky,
                ..
            } => {
                let mut rng = run_rng(*seed, index as u64);
                let mut u: Vec<f64> = draws.iter().map(|_| unit_open(rng.next_u64())).collect();
                if !correlated.is_empty() {
                    let z: Vec<f64> = correlated.iter().map(|&i| normal_quantile(u[i])).collect();
                    for (row, &i) in correlated.iter().enumerate() {
                        let mixed: f64 = (0..=row).map(|k| cholesky[row][k] * z[k]).sum();
                        // Keep u' inside (0, 1): Φ of a finite score can round to 1 in the far tail.
                        u[i] = normal_cdf(mixed).clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON / 2.0);
                    }
                }
                draws
                    .iter()
                    .zip(&self.params)
                    .zip(u)
                    .map(|(((mode, dist), p), u)| mode.apply(p.nominal, dist.quantile(u)))
                    .collect()
            }
        }
    }

    /// The nominal inputs (the base case's values).
    pub fn nominal_inputs(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.nominal).collect()
    }

    /// Runs the case with the given parameter values.
    pub fn run_with(&self, index: usize, inputs: Vec<f64>) -> RunRecord {
        let (outcome, warnings) = self.evaluate_in(&mut self.base.clone(), &inputs);
        RunRecord {
            index,
            inputs,
            outcome,
            warnings,
        }
    }

    /// Runs with the parameters written into `case`, a working copy of the base case (reused
    /// between runs: every parameter is rewritten each time).
    /// Returns the outcome and the number of warnings in the summary.
    fn evaluate_in(&self, case: &mut Value, inputs: &[f64]) -> (Outcome, usize) {
        match self.summary_in(case, inputs) {
            Ok((summary, warnings)) => (Outcome::Ok(flatten(&summary)), warnings),
            Err(f) => (Outcome::Failed(f), 0),
        }
    }

    /// [`Study::evaluate_in`] before the flattening: the run's summary value and its number of
    /// warnings, or why it has none.
    fn summary_in(&self, case: &mut Value, inputs: &[f64]) -> Result<(Value, usize), RunFailure> {
        self.apply(case, inputs)?;
        let summary = self.sim.run(case)?;
        let warnings = crate::sim::warning_count(&summary);
        Ok((summary, warnings))
    }

    /// Writes the parameters into `case` (as [`Study::summary_in`]) and runs it, its metrics
    /// to `f` ([`Simulator::run_metrics`]); returns the summary's number of warnings.
    fn metrics_in(
        &self,
        case: &mut Value,
        inputs: &[f64],
        f: &mut dyn FnMut(&str, f64, bool),
    ) -> Result<usize, RunFailure> {
        self.apply(case, inputs)?;
        self.sim.run_metrics(case, f)
    }

    /// Writes the run's parameter values into `case`.
    fn apply(&self, case: &mut Value, inputs: &[f64]) -> Result<(), RunFailure> {
        for (p, &x) in self.params.iter().zip(inputs) {
            p.apply(case, x)
                .map_err(|e| RunFailure::Invalid(e.to_string()))?;
        }
        Ok(())
    }

    /// The nominal run.
    pub fn run_nominal(&self) -> RunRecord {
        self.run_with(0, self.nominal_inputs())
    }

    /// Runs `range` of the indexed runs in parallel on the current rayon pool, calling
    /// `progress` after each run. The records come back in index order.
    pub fn execute(
        &self,
        range: Range<usize>,
        progress: Option<&(dyn Fn() + Sync)>,
    ) -> Vec<RunRecord> {
        self.execute_reduced(range, progress, &|r| r)
    }

    /// [`Study::execute`] with each record handed to `reduce` on the worker that ran it: what
    /// comes back, in index order, is what `reduce` keeps of each run.
    fn execute_reduced<T: Send>(
        &self,
        range: Range<usize>,
        progress: Option<&(dyn Fn() + Sync)>,
        reduce: &(dyn Fn(RunRecord) -> T + Sync),
    ) -> Vec<T> {
        self.execute_map(range, progress, &|case, i| {
            let inputs = self.inputs(i);
            let (outcome, warnings) = self.evaluate_in(case, &inputs);
            reduce(RunRecord {
                index: i,
                inputs,
                outcome,
                warnings,
            })
        })
    }

    /// `run(case, i)` for each run `i` of `range` in parallel on the current rayon pool
    /// (`case`: a working copy of the base case per worker task), calling `progress` after
    /// each run; the results in index order.
    fn execute_map<T: Send>(
        &self,
        range: Range<usize>,
        progress: Option<&(dyn Fn() + Sync)>,
        run: &(dyn Fn(&mut Value, usize) -> T + Sync),
    ) -> Vec<T> {
        range
            .into_par_iter()
            .map_init(
                || self.base.clone(),
                |case, i| {
                    let out = run(case, i);
                    if let Some(p) = progress {
                        p();
                    }
                    out
                },
            )
            .collect()
    }

    /// [`Study::execute`] in chunks, checking `cancel` before each: once it is set, the runs
    /// not yet started are skipped and the result is None (no partial table). A chunk holds
    /// [`CANCEL_CHUNK_PER_THREAD`] runs per worker thread of the current rayon pool, so a
    /// cancellation takes effect within about that many run times; every run still depends
    /// only on (study, index), so the records are those of [`Study::execute`], bit for bit.
    pub fn execute_until(
        &self,
        range: Range<usize>,
        progress: Option<&(dyn Fn() + Sync)>,
        cancel: &std::sync::atomic::AtomicBool,
    ) -> Option<Vec<RunRecord>> {
        let mut records = Vec::with_capacity(range.len());
        self.execute_chunks(range, progress, Some(cancel), &|r| r, &mut |chunk| {
            records.extend(chunk)
        })
        .then_some(records)
    }

    /// Runs `range` in chunks of [`CANCEL_CHUNK_PER_THREAD`] runs per worker thread: each run
    /// is handed to `reduce` on its worker, and each chunk's results go to `sink` in index
    /// order, so what is held at once beyond what `sink` keeps is one chunk. `cancel`, when
    /// given, is checked before each chunk; the result is false if it was set (the runs not
    /// yet started are skipped), true when every run was done.
    pub fn execute_chunks<T: Send>(
        &self,
        range: Range<usize>,
        progress: Option<&(dyn Fn() + Sync)>,
        cancel: Option<&std::sync::atomic::AtomicBool>,
        reduce: &(dyn Fn(RunRecord) -> T + Sync),
        sink: &mut dyn FnMut(Vec<T>),
    ) -> bool {
        self.in_chunks(range, cancel, &mut |chunk| {
            sink(self.execute_reduced(chunk, progress, reduce));
        })
    }

    /// [`Study::execute_chunks`] with each run reduced to `schema`'s columns on its worker
    /// ([`Schema::compact_metrics`]: the [`Schema::compact`] of its record, without the
    /// record's metric names, nor a summary value: [`Simulator::run_metrics`]).
    pub fn execute_compact(
        &self,
        range: Range<usize>,
        progress: Option<&(dyn Fn() + Sync)>,
        cancel: Option<&std::sync::atomic::AtomicBool>,
        schema: &Schema,
        sink: &mut dyn FnMut(Vec<CompactRun>),
    ) -> bool {
        let run = |case: &mut Value, i: usize| {
            let inputs = self.inputs(i);
            schema.compact_metrics(i, inputs, |inputs, f| self.metrics_in(case, inputs, f))
        };
        self.in_chunks(range, cancel, &mut |chunk| {
            sink(self.execute_map(chunk, progress, &run));
        })
    }

    /// Calls `chunk` on the consecutive sub-ranges of `range` of [`CANCEL_CHUNK_PER_THREAD`]
    /// runs per worker thread, checking `cancel` before each; false if it was set.
    fn in_chunks(
        &self,
        range: Range<usize>,
        cancel: Option<&std::sync::atomic::AtomicBool>,
        chunk: &mut dyn FnMut(Range<usize>),
    ) -> bool {
        let size = CANCEL_CHUNK_PER_THREAD * rayon::current_num_threads().max(1);
        let mut start = range.start;
        while start < range.end {
            if cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed)) {
                return false;
            }
            let end = range.end.min(start.saturating_add(size));
            chunk(start..end);
            start = end;
        }
        true
    }

    /// Runs the nominal case and checks the constraint, objective and key-metric names against
    /// its metrics: what `edl check` and `edl study` both do before any indexed run. A nominal
    /// run that fails is returned as it is (its failure is reported; the names cannot be
    /// checked against a run that produced none).
    pub fn run_nominal_checked(&self) -> Result<RunRecord, StudyError> {
        let nominal = self.run_nominal();
        if let Outcome::Ok(metrics) = &nominal.outcome {
            let names: Vec<String> = metrics.iter().map(|m| m.name.clone()).collect();
            self.check_metric_names(&names)?;
        }
        Ok(nominal)
    }

    /// Checks that the constraint, objective and key-metric names exist among `metrics`
    /// (the nominal run's), suggesting the nearest ones otherwise.
    pub fn check_metric_names(&self, metrics: &[String]) -> Result<(), StudyError> {
        let mut named: Vec<(String, &str)> = Vec::new();
        for (k, c) in self.spec.constraints.iter().enumerate() {
            if let Constraint::AtMost { metric, .. } | Constraint::AtLeast { metric, .. } = c {
                named.push((format!("constraints[{k}].metric"), metric));
            }
        }
        if let Some(o) = &self.spec.objective {
            named.push(("objective".to_string(), o.metric()));
        }
        for (k, m) in self.spec.key_metrics.iter().enumerate() {
            named.push((format!("key_metrics[{k}]"), m));
        }
        for (field, name) in named {
            if !metrics.iter().any(|m| m == name) {
                let near = crate::path::nearest(name, metrics, 5);
                let q = quoted(name);
                let top = field.split(['[', '.']).next().unwrap_or_default();
                return Err(invalid(
                    &self.file,
                    &self.text,
                    field.clone(),
                    &[top, q.as_str()],
                    format!(
                        "unknown metric `{name}`; nearest metrics of the nominal run: {}",
                        near.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// For a `Choice` dispersion: its values checked (not empty, all of one kind: the
/// distribution's own validation) and its mode (`Absolute` only); then the strings of a
/// Choice of strings (None for any other dispersion). Errors: (sub-field, message).
fn check_choice(d: &Dispersion) -> Result<Option<Vec<String>>, (&'static str, String)> {
    let Distribution::Choice { values } = &d.distribution else {
        return Ok(None);
    };
    d.distribution.validate()?;
    if d.mode != Mode::Absolute {
        return Err((
            "mode",
            format!(
                "a Choice needs mode Absolute (the value is the drawn element), not {:?}",
                d.mode
            ),
        ));
    }
    Ok(values
        .iter()
        .map(|v| v.as_text().map(str::to_string))
        .collect())
}

/// The parameter of a Choice of strings at `path`: the base case must hold a string there;
/// each distinct string is written into a copy of the base case and checked with its files
/// ([`Simulator::check_files`]) once. Errors: (Some(position of the first occurrence of the
/// string at fault), message), or (None, message) for the path itself.
fn text_parameter(
    path: &ParamPath,
    texts: Vec<String>,
    base: &Value,
    sim: &dyn Simulator,
) -> Result<Parameter, (Option<usize>, String)> {
    let nominal_text = path.get_text(base).map_err(|e| (None, e.to_string()))?;
    let mut checked: Vec<&str> = Vec::new();
    for (j, text) in texts.iter().enumerate() {
        if checked.contains(&text.as_str()) {
            continue;
        }
        checked.push(text);
        let mut probe = base.clone();
        path.set_text(&mut probe, text)
            .map_err(|e| (Some(j), e.to_string()))?;
        sim.check_files(&probe).map_err(|e| {
            (
                Some(j),
                format!("`{}` cannot be \"{text}\": {}", path.as_str(), e.message()),
            )
        })?;
    }
    let mut labels = texts;
    let nominal = match labels.iter().position(|t| t == nominal_text) {
        Some(k) => k,
        None => {
            labels.push(nominal_text.to_string());
            labels.len() - 1
        }
    };
    Ok(Parameter {
        path: path.clone(),
        nominal: nominal as f64,
        base_list: None,
        labels: Some(labels),
    })
}

/// Checks that every value a dispersion can give its parameter is finite and within
/// ±[`MAX_MAGNITUDE`] (for a `[*]` scale factor: every element of the scaled list), from the
/// extreme draws of the distribution ([`Distribution::extremes`]) through the mode.
fn check_draws(p: &Parameter, mode: Mode, dist: &Distribution) -> Result<(), String> {
    use edl_core::limits::format_number as fnum;
    let (lo, hi) = dist.extremes();
    let largest_base = p
        .base_list
        .as_ref()
        .map_or(1.0, |l| l.iter().fold(0.0_f64, |m, b| m.max(b.abs())));
    for delta in [lo, hi] {
        let x = mode.apply(p.nominal, delta);
        let reach = x.abs() * largest_base;
        if !(reach.is_finite() && reach <= MAX_MAGNITUDE) {
            return Err(format!(
                "a draw can give `{}` the value {} (nominal {}, variate {}): every value must lie in [-{m}, {m}]",
                p.path.as_str(),
                fnum(x * largest_base),
                fnum(p.nominal),
                fnum(delta),
                m = fnum(MAX_MAGNITUDE)
            ));
        }
    }
    Ok(())
}

/// Run `index`'s generator: PCG-64 with state and stream from SplitMix64 over (seed, index).
pub fn run_rng(seed: u64, index: u64) -> Pcg64 {
    let a = splitmix64(seed ^ 0x5eed_0000_0000_0000);
    let b = splitmix64(a ^ splitmix64(index));
    let c = splitmix64(b ^ 0x0123_4567_89ab_cdef);
    let d = splitmix64(c ^ index.rotate_left(32));
    let state = (u128::from(b) << 64) | u128::from(c);
    let stream = (u128::from(d) << 64) | u128::from(a);
    Pcg64::new(state, stream)
}
