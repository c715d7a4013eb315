//! The ParSim/TumSim validation cases listed in `validation/cases/manifest.ron`.
//!
//! Each entry names a case file (an example in `examples/` is referenced by its path, never
//! copied), optional parameter overrides applied to the case's JSON form (the way edl-study
//! overrides parameters), the quantities to compare, their references and their gates, and
//! the plots to draw. Gates come from the issues (ASPIRE and Stratos III from issue 4); a
//! quantity the paper's figures cannot reproduce is `NotGated`, and the case's notes say why.
//!
//! Closed-form references (Kepler orbit, tanh drop, steady descent) are computed from the
//! case's own inputs, so that the case file is the single source of its parameters.
//!
//! Every row is of a kind: `Reference` (an independent reference, counted in the report's
//! headline) or `Consistency` (edl against its own inputs or a second run of itself, counted
//! apart). The kind is declared in the manifest and checked against how the row is built
//! ([`checks::row_problem`]), so that a case input can never be counted as a validation.
//!
//! One concept per file: [`schema`] (the manifest's types and loading), [`run`] (a case run
//! through edl-study, with overrides), [`expr`] (the small arithmetic language of the rows'
//! values), [`closed_form`] (Kepler orbit, tanh drop, terminal speed), [`two_mass`] (the
//! snatch and the damping of two masses on an elastic line), [`signal`] (dominant frequency),
//! [`decrement`] (logarithmic decrement of a sampled oscillation), [`energy`] (the mechanical
//! energy of two masses on an elastic line from the trajectory), [`checks`] (rows into report checks, their categories, conditions) and
//! [`figures`] (the plots a case asks for).
//!
//! The manifest is the one place where a paper figure is gated: the test in `paper_gates`
//! runs every case that gates one through [`run_case`] and asserts that its gated rows pass
//! (`cargo test -p xtask`), and edl-parsim's tests no longer restate those gates.

mod checks;
mod closed_form;
mod decrement;
mod energy;
mod expr;
mod figures;
#[cfg(test)]
mod paper_gates;
mod run;
mod schema;
mod signal;
mod two_mass;

use std::path::Path;

use crate::model::{CaseResult, Category, Check, Section};
use crate::reference::References;

use checks::{Variant, check_from_spec, condition};
use figures::draw;
pub use run::{Run, run_file};
pub use schema::{Against, Condition, Engine, Manifest};

/// Runs manifest entry `index`.
pub fn run_case(manifest: &Manifest, index: usize, root: &Path, refs: &References) -> CaseResult {
    let spec = &manifest.cases[index];
    let mut section = Section {
        id: spec.id.clone(),
        title: spec.title.clone(),
        short: spec.id.clone(),
        case_files: vec![spec.path.clone()],
        source: spec.source.clone(),
        description: spec.description.clone(),
        notes: spec.notes.clone(),
        ..Section::default()
    };
    if !spec.overrides.is_empty() {
        let list: Vec<String> = spec
            .overrides
            .iter()
            .map(|(p, v)| format!("`{p}` = `{v}`"))
            .collect();
        section.description = format!(
            "{}\n\nRun with these overrides of the case file: {}.",
            section.description,
            list.join(", ")
        );
    }
    let run = run_file(spec.engine, &root.join(&spec.path), &spec.overrides);
    let run = match run {
        Ok(r) => Some(r),
        Err(e) => {
            section
                .checks
                .push(Check::failed_run("edl run", &format!("{e:#}")));
            None
        }
    };
    // Second runs of the case with further overrides, once per distinct override set.
    let mut variant_sets: Vec<Vec<(String, String)>> = Vec::new();
    for c in &spec.checks {
        if let Against::Variant { overrides, .. } = &c.against {
            if !variant_sets.contains(overrides) {
                variant_sets.push(overrides.clone());
            }
        }
    }
    let variants: Vec<Variant> = variant_sets
        .into_iter()
        .map(|extra| {
            let mut all = spec.overrides.clone();
            all.extend(extra.iter().cloned());
            let r =
                run_file(spec.engine, &root.join(&spec.path), &all).map_err(|e| format!("{e:#}"));
            (extra, r)
        })
        .collect();
    for c in &spec.checks {
        match check_from_spec(
            c,
            spec.ungated_reason.as_deref(),
            run.as_ref(),
            refs,
            &variants,
        ) {
            Ok(check) => section.checks.push(check),
            Err(e) => section
                .checks
                .push(Check::failed_run("manifest entry", &format!("{e:#}"))),
        }
    }
    for (cond, gated) in &spec.conditions {
        let (holds, detail) = match &run {
            Some(r) => condition(cond, r),
            None => (None, String::new()),
        };
        let name = match cond {
            Condition::EnvelopesPass => "every envelope check passes",
        };
        // A condition checks the run against the case's own limits (its envelope), not
        // against an independent reference.
        let mut check = Check::condition(name, holds, &detail, *gated);
        check.category = Category::Consistency;
        section.checks.push(check);
    }
    let mut plots = Vec::new();
    if let Some(r) = &run {
        for (k, p) in spec.plots.iter().enumerate() {
            match draw(spec, p, r, root, refs) {
                Ok((plot, caption)) => {
                    section.plots.push((plot.file.clone(), caption));
                    plots.push(plot);
                }
                Err(e) => section.notes.push(format!("Plot {k} not drawn: {e:#}")),
            }
        }
    }
    CaseResult {
        sections: vec![section],
        plots,
    }
}
