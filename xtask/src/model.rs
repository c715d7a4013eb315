//! The data model of the validation report: checks, their status, and one section per case.

use std::fmt::Write as _;

use serde::Deserialize;

/// Outcome of one compared quantity.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Within its tolerance.
    Pass,
    /// Outside its tolerance, or the value could not be computed.
    Fail,
    /// Not run: the data set is missing; the text names what to set.
    Skipped(String),
    /// Compared and shown, but deliberately not gated (the section explains why).
    NotGated,
}

impl Status {
    /// Short label used in the tables.
    pub fn label(&self) -> &'static str {
        match self {
            Status::Pass => "PASS",
            Status::Fail => "FAIL",
            Status::Skipped(_) => "SKIPPED",
            Status::NotGated => "compared, not gated",
        }
    }
}

/// What a row compares edl with; only `Reference` rows count in the report's headline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum Category {
    /// An independent reference: published data (flight, another tool, the paper's own
    /// predictions), the standard, NASA's check-cases, or a closed-form solution.
    #[default]
    Reference,
    /// edl against itself or against its own inputs: a case input against the paper's stated
    /// input, default against tight integration tolerances, the case's own envelope, a
    /// regression pin. Still gated (a FAIL fails `validate`) but counted apart.
    Consistency,
}

impl Category {
    /// Short label used in the tables.
    pub fn label(self) -> &'static str {
        match self {
            Category::Reference => "reference",
            Category::Consistency => "consistency",
        }
    }
}

/// How a check is gated.
#[derive(Clone, Debug, PartialEq)]
pub enum Tolerance {
    /// |edl − reference| ≤ value (in the check's unit).
    Abs(f64),
    /// |edl − reference| / |reference| ≤ value.
    Rel(f64),
    /// The error metric itself (already a max |Δ| or a max relative error) must be ≤ value.
    Max(f64),
    /// A yes/no condition that must hold.
    Condition,
    /// Shown, not gated.
    None,
}

/// One compared quantity.
#[derive(Clone, Debug)]
pub struct Check {
    /// What is compared (with the unit in brackets where it helps).
    pub quantity: String,
    /// The unit of the edl / reference columns.
    pub unit: String,
    /// edl's value, formatted; "—" when it could not be computed.
    pub edl: String,
    /// The reference value, formatted, with a short label of its source.
    pub reference: String,
    /// The paper's ParSim/TumSim figure where the paper gives one, formatted.
    pub paper: String,
    /// The error, formatted ("—" if none).
    pub error: String,
    /// The tolerance, formatted.
    pub tolerance: String,
    /// PASS / FAIL / SKIPPED / compared, not gated.
    pub status: Status,
    /// Short remark shown in the section table.
    pub note: String,
    /// Checks of one group share one row of the headline table.
    pub group: Option<String>,
    /// Reference or consistency.
    pub category: Category,
    /// The signed relative difference (edl − reference)/|reference| when one was computed
    /// (ranks the largest ungated differences of the headline).
    pub relative_error: Option<f64>,
    /// Why a "compared, not gated" row is not gated (shown in the headline's list).
    pub reason: String,
}

impl Check {
    /// A check whose data set is missing: SKIPPED, or FAIL when `ci` is true (under CI a
    /// reference comparison must never pass silently without its data).
    pub fn skipped(
        quantity: &str,
        tolerance: &Tolerance,
        unit: &str,
        reason: &str,
        ci: bool,
    ) -> Check {
        let (status, note) = if ci {
            (
                Status::Fail,
                format!("data set missing and `CI` is set: {reason}"),
            )
        } else {
            (Status::Skipped(reason.to_string()), String::new())
        };
        Check {
            quantity: quantity.to_string(),
            unit: unit.to_string(),
            edl: "—".into(),
            reference: "—".into(),
            paper: "—".into(),
            error: "—".into(),
            tolerance: tolerance_text(tolerance, unit),
            status,
            note,
            group: None,
            category: Category::Reference,
            relative_error: None,
            reason: String::new(),
        }
    }

    /// Compares an edl value with a reference value.
    ///
    /// The error is edl − reference (absolute, in `unit`) for `Abs`, and the relative error
    /// (edl − reference)/|reference| for `Rel` and `None`; a missing or non-finite edl value
    /// fails a gated check.
    pub fn value(
        quantity: &str,
        unit: &str,
        edl: Option<f64>,
        reference: f64,
        reference_label: &str,
        paper: Option<(String, f64)>,
        tolerance: Tolerance,
    ) -> Check {
        let edl_ok = edl.filter(|v| v.is_finite());
        let u = if unit == "-" { "" } else { unit };
        let relative_error = edl_ok
            .filter(|_| reference != 0.0)
            .map(|v| (v - reference) / reference.abs());
        let (error, err_text) = match (edl_ok, &tolerance) {
            (Some(v), Tolerance::Abs(_)) => {
                let e = v - reference;
                (
                    Some(e.abs()),
                    format!("{} {u}", signed(e)).trim_end().to_string(),
                )
            }
            (Some(v), _) if reference != 0.0 => {
                let e = (v - reference) / reference.abs();
                (Some(e.abs()), percent(e))
            }
            (Some(v), _) => {
                let e = v - reference;
                (
                    Some(e.abs()),
                    format!("{} {u}", signed(e)).trim_end().to_string(),
                )
            }
            (None, _) => (None, "—".to_string()),
        };
        let status = match (&tolerance, error) {
            (Tolerance::None, _) => Status::NotGated,
            (_, None) => Status::Fail,
            (Tolerance::Abs(t) | Tolerance::Rel(t) | Tolerance::Max(t), Some(e)) => {
                if e <= *t {
                    Status::Pass
                } else {
                    Status::Fail
                }
            }
            (Tolerance::Condition, Some(_)) => Status::Fail,
        };
        let paper_text = match paper {
            Some((label, v)) => format!("{} ({label})", num(v)),
            None => "—".into(),
        };
        Check {
            quantity: quantity.to_string(),
            unit: unit.to_string(),
            edl: edl_ok.map_or("—".to_string(), num),
            reference: if reference_label.is_empty() {
                num(reference)
            } else {
                format!("{} ({reference_label})", num(reference))
            },
            paper: paper_text,
            error: err_text,
            tolerance: tolerance_text(&tolerance, unit),
            status,
            note: if edl.is_some() && edl_ok.is_none() {
                "edl value is not finite".into()
            } else if edl.is_none() {
                "edl value missing".into()
            } else {
                String::new()
            },
            group: None,
            category: Category::Reference,
            relative_error,
            reason: String::new(),
        }
    }

    /// A check on an error metric that is already computed (for example the largest |Δ| over a
    /// time history). `metric` is None when it could not be computed (a gated check then fails).
    pub fn metric(
        quantity: &str,
        unit: &str,
        metric: Option<f64>,
        reference_label: &str,
        limit: Option<f64>,
        note: &str,
    ) -> Check {
        let metric = metric.filter(|m| m.is_finite());
        let (tolerance, status) = match (limit, metric) {
            (None, _) => (Tolerance::None, Status::NotGated),
            (Some(l), Some(m)) if m <= l => (Tolerance::Max(l), Status::Pass),
            (Some(l), _) => (Tolerance::Max(l), Status::Fail),
        };
        Check {
            quantity: quantity.to_string(),
            unit: unit.to_string(),
            edl: "—".into(),
            reference: reference_label.to_string(),
            paper: "—".into(),
            error: metric.map_or("—".to_string(), |m| {
                format!("{} {unit}", num(m)).trim_end().to_string()
            }),
            tolerance: tolerance_text(&tolerance, unit),
            status,
            note: note.to_string(),
            group: None,
            category: Category::Reference,
            relative_error: None,
            reason: String::new(),
        }
    }

    /// A yes/no condition (for example "every envelope check passes").
    pub fn condition(quantity: &str, holds: Option<bool>, detail: &str, gated: bool) -> Check {
        let status = match (gated, holds) {
            (false, _) => Status::NotGated,
            (true, Some(true)) => Status::Pass,
            (true, _) => Status::Fail,
        };
        Check {
            quantity: quantity.to_string(),
            unit: String::new(),
            edl: match holds {
                Some(true) => "yes".into(),
                Some(false) => "no".into(),
                None => "—".into(),
            },
            reference: "yes".into(),
            paper: "—".into(),
            error: "—".into(),
            tolerance: if gated {
                "must hold".into()
            } else {
                "—".into()
            },
            status,
            note: detail.to_string(),
            group: None,
            category: Category::Reference,
            relative_error: None,
            reason: String::new(),
        }
    }

    /// A check that could not be evaluated because the run itself failed.
    pub fn failed_run(quantity: &str, message: &str) -> Check {
        Check {
            quantity: quantity.to_string(),
            unit: String::new(),
            edl: "—".into(),
            reference: "—".into(),
            paper: "—".into(),
            error: "—".into(),
            tolerance: "—".into(),
            status: Status::Fail,
            note: message.to_string(),
            group: None,
            category: Category::Reference,
            relative_error: None,
            reason: String::new(),
        }
    }
}

/// One case of the report.
#[derive(Clone, Debug, Default)]
pub struct Section {
    /// Stable identifier (anchor, plot file prefix).
    pub id: String,
    /// Heading.
    pub title: String,
    /// Short name for the headline table.
    pub short: String,
    /// The case file(s) run, relative to the workspace root.
    pub case_files: Vec<String>,
    /// Where the reference figures come from (markdown).
    pub source: String,
    /// What is compared and how (markdown).
    pub description: String,
    /// The compared quantities, in order.
    pub checks: Vec<Check>,
    /// Plots: (file name in validation/report/, caption).
    pub plots: Vec<(String, String)>,
    /// Extra paragraphs (explanations, "compared, not gated" reasons).
    pub notes: Vec<String>,
}

impl Section {
    /// True when any check of the section failed.
    pub fn failed(&self) -> bool {
        self.checks.iter().any(|c| c.status == Status::Fail)
    }
}

/// A plot rendered in memory: file name and SVG text.
#[derive(Clone, Debug)]
pub struct Plot {
    /// File name inside validation/report/.
    pub file: String,
    /// The SVG document.
    pub svg: String,
}

/// What one case task produces.
#[derive(Debug, Default)]
pub struct CaseResult {
    /// Sections (usually one).
    pub sections: Vec<Section>,
    /// Plots to write.
    pub plots: Vec<Plot>,
}

/// Formats a number with six significant digits, without exponent for ordinary magnitudes.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e7).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).clamp(0, 9) as usize;
        let s = format!("{v:.digits$}");
        trim_zeros(&s)
    } else {
        let s = format!("{v:.4e}");
        // Trim the mantissa's trailing zeros: 1.2000e-5 -> 1.2e-5.
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        }
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        let t = s.trim_end_matches('0').trim_end_matches('.');
        t.to_string()
    } else {
        s.to_string()
    }
}

/// A signed number (+/−).
pub fn signed(v: f64) -> String {
    if v >= 0.0 {
        format!("+{}", num(v))
    } else {
        num(v)
    }
}

/// A signed relative error as a percentage.
pub fn percent(e: f64) -> String {
    let p = 100.0 * e;
    if p == 0.0 {
        return "0 %".into();
    }
    if p.abs() >= 0.01 {
        format!("{}{:.2} %", if p >= 0.0 { "+" } else { "" }, p)
    } else {
        format!("{} %", signed(p))
    }
}

/// Text of a tolerance.
pub fn tolerance_text(t: &Tolerance, unit: &str) -> String {
    let unit = if unit == "-" { "" } else { unit };
    match t {
        Tolerance::Abs(v) => format!("± {} {unit}", num(*v)).trim_end().to_string(),
        Tolerance::Rel(v) => {
            let mut s = String::new();
            let p = 100.0 * v;
            let _ = write!(s, "± {} %", num(p));
            s
        }
        Tolerance::Max(v) => format!("≤ {} {unit}", num(*v)).trim_end().to_string(),
        Tolerance::Condition => "must hold".into(),
        Tolerance::None => "—".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_formatting_is_stable() {
        assert_eq!(num(1190.0), "1190");
        assert_eq!(num(0.123456789), "0.123457");
        assert_eq!(num(42332.0), "42332");
        assert_eq!(num(1.2e-5), "1.2e-5");
        assert_eq!(num(-3.5), "-3.5");
        assert_eq!(percent(-0.0039), "-0.39 %");
    }

    #[test]
    fn relative_check_gates() {
        let c = Check::value(
            "x",
            "m",
            Some(101.0),
            100.0,
            "",
            None,
            Tolerance::Rel(0.005),
        );
        assert_eq!(c.status, Status::Fail);
        let c = Check::value(
            "x",
            "m",
            Some(100.4),
            100.0,
            "",
            None,
            Tolerance::Rel(0.005),
        );
        assert_eq!(c.status, Status::Pass);
        let c = Check::value("x", "m", None, 100.0, "", None, Tolerance::Abs(1.0));
        assert_eq!(c.status, Status::Fail);
        let c = Check::value("x", "m", Some(f64::NAN), 100.0, "", None, Tolerance::None);
        assert_eq!(c.status, Status::NotGated);
    }

    #[test]
    fn missing_data_fails_under_ci() {
        let local = Check::skipped("x", &Tolerance::Max(1.0), "m", "set EDL_X_DIR", false);
        assert_eq!(local.status, Status::Skipped("set EDL_X_DIR".into()));
        let ci = Check::skipped("x", &Tolerance::Max(1.0), "m", "set EDL_X_DIR", true);
        assert_eq!(ci.status, Status::Fail);
        assert!(ci.note.contains("EDL_X_DIR"), "{}", ci.note);
    }

    #[test]
    fn relative_error_is_recorded_for_ungated_rows() {
        let c = Check::value("x", "m", Some(110.0), 100.0, "", None, Tolerance::None);
        assert_eq!(c.status, Status::NotGated);
        assert_eq!(c.relative_error, Some(0.1));
        let c = Check::value("x", "m", Some(1.0), 0.0, "", None, Tolerance::None);
        assert_eq!(c.relative_error, None);
    }
}
