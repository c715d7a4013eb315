//! Manifest rows into the report's checks: the value of the run against a published figure,
//! the paper's own prediction, a second run of the case or a computed reference; the row's
//! category checked against how it is built ([`row_problem`]); and the conditions (every
//! envelope check passes).

use anyhow::{Context, Result, bail};
use serde_json::Value;

use super::expr::eval;
use super::run::Run;
use super::schema::{Against, CheckSpec, Condition, Gate};
use crate::model::{Category, Check, Tolerance};
use crate::reference::{Kind, References};

/// A second run of a case: its extra overrides and the run (or why it failed).
pub type Variant = (Vec<(String, String)>, Result<Run, String>);

/// Why a manifest row is malformed for the report: a category that contradicts how the row
/// is built, or a `NotGated` reference row without a reason.
pub fn row_problem(
    spec: &CheckSpec,
    case_reason: Option<&str>,
    refs: &References,
) -> Option<String> {
    if let Some(required) = spec.required_category(refs) {
        if spec.kind != required {
            return Some(format!(
                "declared `{:?}` but compares a case input, a second run or a paper input: it \
                 must say `kind: {required:?}`",
                spec.kind
            ));
        }
    }
    let no_reason = spec.reason.is_none() && case_reason.is_none();
    if matches!(spec.gate, Gate::NotGated) && spec.kind == Category::Reference && no_reason {
        return Some(
            "a `NotGated` reference row needs a `reason` (or the case an `ungated_reason`)".into(),
        );
    }
    None
}

/// The report's check of the row `spec`.
pub fn check_from_spec(
    spec: &CheckSpec,
    case_reason: Option<&str>,
    run: Option<&Run>,
    refs: &References,
    variants: &[Variant],
) -> Result<Check> {
    if let Some(problem) = row_problem(spec, case_reason, refs) {
        bail!("manifest row: {problem}");
    }
    let variant = |o: &[(String, String)]| -> Result<&Run, String> {
        match variants.iter().find(|(k, _)| k.as_slice() == o) {
            Some((_, Ok(r))) => Ok(r),
            Some((_, Err(e))) => Err(e.clone()),
            None => Err("variant run missing".into()),
        }
    };
    let value = |r: &Run| eval(&spec.value, r).map(|v| v * spec.scale);
    let (edl, err) = match run {
        Some(r) => match value(r) {
            Ok(v) => (Some(v), None),
            Err(e) => (None, Some(format!("{e:#}"))),
        },
        None => (None, None),
    };
    let tolerance = |relative_default: bool| match spec.gate {
        Gate::Rel(t) => Tolerance::Rel(t),
        Gate::Abs(t) => Tolerance::Abs(t),
        Gate::Condition => Tolerance::Condition,
        Gate::NotGated => {
            let _ = relative_default;
            Tolerance::None
        }
    };
    let mut check = match &spec.against {
        Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) => {
            let f = refs.get(id)?;
            let (reference, label, paper) = match &spec.against {
                Against::Figure(_) => {
                    let paper = match (f.parsim, f.tumsim) {
                        (Some(p), _) => Some(("ParSim".to_string(), p)),
                        (None, Some(t)) => Some(("TumSim".to_string(), t)),
                        _ => None,
                    };
                    let label = if f.approx {
                        format!("≈, {}", f.kind.label())
                    } else {
                        f.kind.label().to_string()
                    };
                    (f.value, label, paper)
                }
                Against::PaperParSim(_) => (
                    f.parsim
                        .with_context(|| format!("figure {id} has no ParSim value"))?,
                    "paper ParSim".to_string(),
                    None,
                ),
                _ => (
                    f.tumsim
                        .with_context(|| format!("figure {id} has no TumSim value"))?,
                    "paper TumSim".to_string(),
                    None,
                ),
            };
            let mut c = Check::value(
                spec.quantity.as_deref().unwrap_or(&f.quantity),
                &f.unit,
                edl,
                reference,
                &label,
                paper,
                tolerance(true),
            );
            if f.kind == Kind::PaperInput && c.note.is_empty() {
                c.note = "case input against the paper's input".into();
            }
            c
        }
        Against::Variant {
            label,
            overrides,
            unit,
            value: reference_value,
        } => {
            let quantity = spec.quantity.as_deref().unwrap_or("value");
            match variant(overrides) {
                Ok(r) => match eval(reference_value.as_ref().unwrap_or(&spec.value), r) {
                    Ok(reference) => Check::value(
                        quantity,
                        unit,
                        edl,
                        reference * spec.scale,
                        label,
                        None,
                        tolerance(true),
                    ),
                    Err(e) => Check::failed_run(quantity, &format!("{label}: {e:#}")),
                },
                Err(e) => Check::failed_run(quantity, &format!("{label}: {e}")),
            }
        }
        Against::Computed {
            label,
            quantity,
            unit,
            value: vs,
        } => {
            let reference = match run {
                Some(r) => eval(vs, r).ok(),
                None => None,
            };
            match reference {
                Some(reference) => Check::value(
                    spec.quantity.as_deref().unwrap_or(quantity),
                    unit,
                    edl,
                    reference,
                    label,
                    None,
                    tolerance(true),
                ),
                None => Check::failed_run(quantity, "the reference could not be computed"),
            }
        }
    };
    if let Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) = &spec.against
    {
        let source = &refs.get(id)?.source;
        check.note = if check.note.is_empty() {
            source.clone()
        } else {
            format!("{}; {source}", check.note)
        };
    }
    check.group.clone_from(&spec.group);
    check.category = spec.kind;
    if matches!(spec.gate, Gate::NotGated) {
        check.reason = spec
            .reason
            .clone()
            .or_else(|| case_reason.map(str::to_string))
            .unwrap_or_default();
    }
    if let Some(e) = err {
        check.note = e;
    } else if let Some(n) = &spec.note {
        if check.note.is_empty() {
            check.note = n.clone();
        } else {
            check.note = format!("{}; {n}", check.note);
        }
    }
    Ok(check)
}

/// Whether the condition holds for the run, and the detail shown.
pub fn condition(cond: &Condition, run: &Run) -> (Option<bool>, String) {
    match cond {
        Condition::EnvelopesPass => {
            let Some(stages) = run.summary.get("stages").and_then(Value::as_array) else {
                return (None, "summary has no `stages`".into());
            };
            if stages.is_empty() {
                return (None, "no stages".into());
            }
            let mut all = true;
            let mut detail = Vec::new();
            for (i, s) in stages.iter().enumerate() {
                let name = s
                    .get("name")
                    .and_then(Value::as_str)
                    .map_or_else(|| format!("stage {i}"), str::to_string);
                match s
                    .get("envelope")
                    .and_then(|e| e.get("pass"))
                    .and_then(Value::as_bool)
                {
                    Some(p) => {
                        all &= p;
                        detail.push(format!("{name}: {}", if p { "pass" } else { "FAIL" }));
                    }
                    None => {
                        return (None, format!("{name}: no `envelope.pass`"));
                    }
                }
            }
            (Some(all), detail.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::Manifest;
    use crate::util::workspace_root;

    /// Every row declares the category its construction requires (case inputs, second runs
    /// and paper inputs are consistency checks), every `NotGated` reference row has a reason,
    /// and the headline's reference rows exclude the 58 Table 5 input rows, the 9
    /// default-vs-tight rows and the 24 rows of elastic lines against the instantaneous model
    /// (15 of Stratos III, 9 of SuperMax).
    #[test]
    fn manifest_rows_are_categorised() {
        let root = workspace_root();
        let refs = References::load(&root.join("validation/reference")).unwrap_or_default();
        let manifest = Manifest::load(&root.join("validation/cases/manifest.ron"))
            .unwrap_or(Manifest { cases: vec![] });
        let mut table5 = 0;
        let mut variants = 0;
        for case in &manifest.cases {
            for check in &case.checks {
                let problem = row_problem(check, case.ungated_reason.as_deref(), &refs);
                assert!(problem.is_none(), "{}: {problem:?}", case.id);
                if check.group.as_deref() == Some("Table 5 inputs") {
                    assert_eq!(check.kind, Category::Consistency);
                    table5 += 1;
                }
                if matches!(check.against, Against::Variant { .. }) {
                    assert_eq!(check.kind, Category::Consistency);
                    variants += 1;
                }
            }
        }
        assert_eq!((table5, variants), (58, 9 + 15 + 9));
        // The α = 90 case no longer repeats the α = 0 landing-speed row.
        let a90 = manifest.cases.iter().find(|c| c.id == "stratos3_alpha90");
        assert!(a90.is_some_and(|c| c.checks.iter().all(|k| !matches!(
            &k.against,
            Against::Figure(id) if id == "stratos3_a90.landing_speed"
        ))));
    }

    /// A row comparing a case input that calls itself a reference is refused, and so is an
    /// ungated reference row without a reason.
    #[test]
    fn miscategorised_rows_are_refused() {
        let refs = References::default();
        let row =
            |text: &str| ron::from_str::<CheckSpec>(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let input = row(
            "(value: Input(\"body.mass_kg\"), against: Computed(label: \"x\", \
                         quantity: \"m\", unit: \"kg\", value: Const(16.0)), gate: Rel(1e-12))",
        );
        assert!(row_problem(&input, None, &refs).is_some());
        let ungated = row(
            "(value: Summary(\"landing.time_s\"), against: Computed(label: \"x\", \
                           quantity: \"t\", unit: \"s\", value: Const(1.0)), gate: NotGated)",
        );
        assert!(row_problem(&ungated, None, &refs).is_some());
        assert!(row_problem(&ungated, Some("why"), &refs).is_none());
    }
}
