//! The paper's figures are gated once, in `validation/cases/manifest.ron`. This test runs every
//! manifest case that gates a paper figure through the code `cargo xtask validate` uses
//! ([`run_case`]) and asserts that each of its gated rows passes, so that
//! `cargo test -p xtask` fails wherever `cargo xtask validate` would on those cases. The number
//! of gated rows per case is pinned too: a gate removed from the manifest shows here.
//!
//! edl-parsim's `tests/validation.rs` keeps only what the manifest does not check (closed forms
//! at two tolerance settings, invariants of the opening models and the run, regression pins of
//! values the manifest shows ungated); see its module docs for the split.

use super::run_case;
use super::schema::{Against, CaseSpec, Gate, Manifest};
use crate::model::Status;
use crate::reference::References;

/// Whether `spec` gates at least one row against a figure of the paper.
fn gates_a_paper_figure(spec: &CaseSpec) -> bool {
    spec.checks.iter().any(|c| {
        !matches!(c.gate, Gate::NotGated)
            && matches!(
                c.against,
                Against::Figure(_) | Against::PaperParSim(_) | Against::PaperTumSim(_)
            )
    })
}

#[test]
fn every_gated_row_of_the_paper_cases_passes() {
    let root = crate::util::workspace_root();
    let refs = References::load(&root.join("validation/reference")).unwrap();
    let mut manifest = Manifest::load(&root.join("validation/cases/manifest.ron")).unwrap();
    // Plots are drawn by `cargo xtask validate` only; they gate nothing.
    for case in &mut manifest.cases {
        case.plots.clear();
    }
    let mut gated = Vec::new();
    for (index, spec) in manifest.cases.iter().enumerate() {
        if !gates_a_paper_figure(spec) {
            continue;
        }
        let result = run_case(&manifest, index, &root, &refs);
        let mut count = 0;
        for check in result.sections.iter().flat_map(|s| &s.checks) {
            if check.status == Status::NotGated {
                continue;
            }
            println!(
                "{}: {}: edl {} {}, reference {}, error {}, tolerance {}: {}",
                spec.id,
                check.quantity,
                check.edl,
                check.unit,
                check.reference,
                check.error,
                check.tolerance,
                check.status.label()
            );
            assert_eq!(
                check.status,
                Status::Pass,
                "{}: {} (edl {}, reference {}, tolerance {}) {}",
                spec.id,
                check.quantity,
                check.edl,
                check.reference,
                check.tolerance,
                check.note
            );
            count += 1;
        }
        gated.push((spec.id.as_str(), count));
    }
    // ASPIRE: deployment altitude and Mach. Stratos III alpha 0: landing speed, speed before
    // the main, 8 event times against tight tolerances, 30 Table 5 inputs and the envelope
    // condition. Alpha 90: 29 Table 5 inputs (its paper figures are shown, not gated).
    assert_eq!(
        gated,
        [
            ("aspire_sr01", 2),
            ("stratos3_alpha0", 41),
            ("stratos3_alpha90", 29)
        ]
    );
}
