//! The markdown report (validation/report/README.md) and the console table.

use std::fmt::Write as _;

use crate::model::{Category, Check, Section, Status, num, percent};

/// Counts of each status.
#[derive(Clone, Copy, Debug, Default)]
pub struct Totals {
    /// PASS.
    pub pass: usize,
    /// FAIL.
    pub fail: usize,
    /// SKIPPED.
    pub skipped: usize,
    /// Compared, not gated.
    pub not_gated: usize,
}

/// Counts the statuses of the rows of one category over all sections.
pub fn totals(sections: &[Section], category: Category) -> Totals {
    let mut t = Totals::default();
    for c in sections
        .iter()
        .flat_map(|s| s.checks.iter())
        .filter(|c| c.category == category)
    {
        match c.status {
            Status::Pass => t.pass += 1,
            Status::Fail => t.fail += 1,
            Status::Skipped(_) => t.skipped += 1,
            Status::NotGated => t.not_gated += 1,
        }
    }
    t
}

/// Rows of the "largest ungated differences" list: reference rows, compared but not gated,
/// whose relative difference is at least this large.
pub const UNGATED_LISTED_FROM: f64 = 0.05;

/// An ungated reference row listed in the headline.
pub struct Ungated<'a> {
    /// The section (case) it belongs to.
    pub section: &'a Section,
    /// The row.
    pub check: &'a Check,
    /// Its signed relative difference.
    pub relative_error: f64,
}

/// Reference rows compared but not gated whose |relative difference| is at least
/// [`UNGATED_LISTED_FROM`], largest first (ties in report order).
pub fn largest_ungated(sections: &[Section]) -> Vec<Ungated<'_>> {
    let mut rows: Vec<Ungated<'_>> = sections
        .iter()
        .flat_map(|s| s.checks.iter().map(move |c| (s, c)))
        .filter(|(_, c)| c.category == Category::Reference && c.status == Status::NotGated)
        .filter_map(|(section, check)| {
            let e = check.relative_error?;
            (e.abs() >= UNGATED_LISTED_FROM).then_some(Ungated {
                section,
                check,
                relative_error: e,
            })
        })
        .collect();
    rows.sort_by(|a, b| b.relative_error.abs().total_cmp(&a.relative_error.abs()));
    rows
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn status_cell(c: &Check) -> String {
    match &c.status {
        Status::Pass => "PASS".into(),
        Status::Fail => "**FAIL**".into(),
        Status::Skipped(_) => "SKIPPED".into(),
        Status::NotGated => "compared, not gated".into(),
    }
}

/// One row of the headline table.
struct HeadRow {
    case: String,
    quantity: String,
    error: String,
    tolerance: String,
    status: String,
}

/// The summary rows of one category: one per check, one per group, and one counting the
/// section's rows that are compared, not gated.
fn headline_rows(sections: &[Section], category: Category) -> Vec<HeadRow> {
    let mut rows = Vec::new();
    for s in sections {
        let case = format!("[{}](#{})", s.short, anchor(&s.title));
        let checks: Vec<&Check> = s.checks.iter().filter(|c| c.category == category).collect();
        let mut not_gated = 0usize;
        let mut groups_done: Vec<&str> = Vec::new();
        for c in checks.iter().copied() {
            if let (Some(g), false) = (&c.group, c.status == Status::NotGated) {
                if groups_done.contains(&g.as_str()) {
                    continue;
                }
                groups_done.push(g);
                let members: Vec<&Check> = checks
                    .iter()
                    .copied()
                    .filter(|m| {
                        m.group.as_deref() == Some(g.as_str()) && m.status != Status::NotGated
                    })
                    .collect();
                let failing = members.iter().filter(|m| m.status == Status::Fail).count();
                let skipped = members
                    .iter()
                    .any(|m| matches!(m.status, Status::Skipped(_)));
                let gated = members
                    .iter()
                    .any(|m| matches!(m.status, Status::Pass | Status::Fail));
                let status = if failing > 0 {
                    "**FAIL**".to_string()
                } else if skipped {
                    "SKIPPED".to_string()
                } else if gated {
                    "PASS".to_string()
                } else {
                    "compared, not gated".to_string()
                };
                let (quantity, error, tolerance) = if members.len() <= 4 {
                    let join = |f: &dyn Fn(&Check) -> String| {
                        let mut parts: Vec<String> = members.iter().map(|m| f(m)).collect();
                        parts.dedup();
                        parts.join(" / ")
                    };
                    (
                        g.clone(),
                        join(&|m: &Check| m.error.clone()),
                        join(&|m: &Check| m.tolerance.clone()),
                    )
                } else {
                    (
                        format!("{g} ({} values)", members.len()),
                        if failing > 0 {
                            format!("{failing} differ")
                        } else {
                            "all within".into()
                        },
                        members[0].tolerance.clone(),
                    )
                };
                let status = match members.iter().find_map(|m| match &m.status {
                    Status::Skipped(r) => Some(r.clone()),
                    _ => None,
                }) {
                    Some(reason) if failing == 0 => format!("SKIPPED ({reason})"),
                    _ => status,
                };
                rows.push(HeadRow {
                    case: case.clone(),
                    quantity,
                    error,
                    tolerance,
                    status,
                });
                continue;
            }
            match &c.status {
                Status::NotGated => not_gated += 1,
                Status::Skipped(reason) => rows.push(HeadRow {
                    case: case.clone(),
                    quantity: c.quantity.clone(),
                    error: "—".into(),
                    tolerance: c.tolerance.clone(),
                    status: format!("SKIPPED ({reason})"),
                }),
                _ => rows.push(HeadRow {
                    case: case.clone(),
                    quantity: c.quantity.clone(),
                    error: c.error.clone(),
                    tolerance: c.tolerance.clone(),
                    status: status_cell(c),
                }),
            }
        }
        if not_gated > 0 {
            rows.push(HeadRow {
                case: case.clone(),
                quantity: format!(
                    "{not_gated} further figure{} (see the section)",
                    if not_gated == 1 { "" } else { "s" }
                ),
                error: "—".into(),
                tolerance: "—".into(),
                status: "compared, not gated".into(),
            });
        }
    }
    rows
}

/// GitHub-style heading anchor.
pub fn anchor(title: &str) -> String {
    let mut out = String::new();
    for ch in title.chars() {
        if ch.is_alphanumeric() {
            out.extend(ch.to_lowercase());
        } else if ch == ' ' || ch == '-' {
            out.push('-');
        } else if ch == '_' {
            out.push('_');
        }
    }
    out
}

fn summary_table(md: &mut String, rows: &[HeadRow]) {
    let _ = writeln!(md, "| case | quantity | error | tolerance | status |");
    let _ = writeln!(md, "|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            r.case,
            cell(&r.quantity),
            cell(&r.error),
            cell(&r.tolerance),
            cell(&r.status)
        );
    }
    let _ = writeln!(md);
}

/// The count line of one category.
fn count_line(t: Totals) -> String {
    format!(
        "{} PASS, {} FAIL, {} SKIPPED, {} compared, not gated",
        t.pass, t.fail, t.skipped, t.not_gated
    )
}

/// The whole README.md of validation/report/. `data_sets` are (variable, set?); `ci` says
/// whether the `CI` variable was set (a missing data set is then a FAIL).
pub fn markdown(sections: &[Section], data_sets: &[(String, bool)], ci: bool) -> String {
    let mut md = String::new();
    let reference = totals(sections, Category::Reference);
    let consistency = totals(sections, Category::Consistency);
    let _ = writeln!(md, "# edl validation report\n");
    let _ = writeln!(
        md,
        "Generated by `cargo xtask validate` (do not edit by hand: rerun it). Every case of \
         [validation/cases](../cases/README.md) is run, each named quantity is compared with its \
         reference and tolerance, and the command exits non-zero on any FAIL. A case whose data \
         set is missing is SKIPPED, never PASS (and FAIL when the `CI` variable is set). \
         Reference figures and their provenance: [validation/reference](../reference/README.md).\n"
    );
    let _ = writeln!(
        md,
        "Rows are of two kinds. **Reference** rows compare edl with an independent reference: \
         published data (flight measurements, DRAMA, the paper's own predictions), the standard, \
         NASA's check-cases, closed-form solutions. **Consistency** rows compare edl with itself \
         or with its own inputs (a case input against the paper's stated input, default against \
         tight integration tolerances, the case's own envelope); they gate like the others but \
         are counted apart, never in the headline.\n"
    );
    let _ = writeln!(md, "Data sets for this report:\n");
    for (var, set) in data_sets {
        let _ = writeln!(
            md,
            "- `{var}`: {}",
            match (*set, ci) {
                (true, _) => "set",
                (false, false) => "**not set**: its cases are SKIPPED",
                (false, true) => "**not set** and `CI` is set: its cases FAIL",
            }
        );
    }
    let _ = writeln!(
        md,
        "\n**Reference comparisons: {}.**\n",
        count_line(reference)
    );
    let _ = writeln!(
        md,
        "Consistency checks (not counted above; a FAIL still fails `validate`): {}.\n",
        count_line(consistency)
    );
    let _ = writeln!(md, "## Headline\n");
    let _ = writeln!(md, "Reference comparisons only.\n");
    summary_table(&mut md, &headline_rows(sections, Category::Reference));

    let ungated = largest_ungated(sections);
    let _ = writeln!(md, "### Largest ungated differences\n");
    let _ = writeln!(
        md,
        "Every reference row that is compared but not gated and differs from its reference by \
         {} % or more, largest first, with the reason it is not gated ({} rows).\n",
        num(100.0 * UNGATED_LISTED_FROM),
        ungated.len()
    );
    let _ = writeln!(
        md,
        "| case | quantity | edl | reference | difference | why not gated |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for u in &ungated {
        let unit = if u.check.unit.is_empty() || u.check.unit == "-" {
            String::new()
        } else {
            format!(" {}", u.check.unit)
        };
        let _ = writeln!(
            md,
            "| [{}](#{}) | {} | {}{} | {} | {} | {} |",
            u.section.short,
            anchor(&u.section.title),
            cell(&u.check.quantity),
            cell(&u.check.edl),
            cell(&unit),
            cell(&u.check.reference),
            percent(u.relative_error),
            cell(&u.check.reason)
        );
    }
    let _ = writeln!(md);

    let _ = writeln!(md, "## Consistency checks\n");
    let _ = writeln!(
        md,
        "edl against its own inputs or a second run of itself: {}. These rows gate (a FAIL \
         fails `validate`) but are not evidence against an independent reference.\n",
        count_line(consistency)
    );
    summary_table(&mut md, &headline_rows(sections, Category::Consistency));
    for s in sections {
        write_section(&mut md, s);
    }
    md
}

fn write_section(md: &mut String, s: &Section) {
    let _ = writeln!(md, "## {}\n", s.title);
    if !s.case_files.is_empty() {
        let files: Vec<String> = s
            .case_files
            .iter()
            .map(|f| format!("[`{f}`](../../{f})"))
            .collect();
        let _ = writeln!(md, "Case: {}\n", files.join(", "));
    }
    if !s.source.is_empty() {
        let _ = writeln!(md, "Source: {}\n", s.source);
    }
    if !s.description.is_empty() {
        let _ = writeln!(md, "{}\n", s.description);
    }
    let _ = writeln!(
        md,
        "| quantity | edl | reference | paper (ParSim/TumSim) | error | tolerance | status | kind | note |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for c in &s.checks {
        let unit = if c.unit.is_empty() || c.unit == "-" || c.edl == "—" {
            String::new()
        } else {
            format!(" {}", c.unit)
        };
        let note = match &c.status {
            Status::Skipped(reason) if c.note.is_empty() => reason.clone(),
            _ => c.note.clone(),
        };
        let note = match (
            c.status == Status::NotGated,
            c.reason.is_empty(),
            note.is_empty(),
        ) {
            (true, false, true) => format!("not gated: {}", c.reason),
            (true, false, false) => format!("{note}; not gated: {}", c.reason),
            _ => note,
        };
        let _ = writeln!(
            md,
            "| {} | {}{} | {} | {} | {} | {} | {} | {} | {} |",
            cell(&c.quantity),
            cell(&c.edl),
            cell(&unit),
            cell(&c.reference),
            cell(&c.paper),
            cell(&c.error),
            cell(&c.tolerance),
            status_cell(c),
            c.category.label(),
            cell(&note)
        );
    }
    let _ = writeln!(md);
    for n in &s.notes {
        let _ = writeln!(md, "{n}\n");
    }
    for (file, caption) in &s.plots {
        let _ = writeln!(md, "![{caption}]({file})\n\n*{caption}*\n");
    }
}

/// The console table: one line per check, then the counts of each kind.
pub fn console(sections: &[Section]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<28} {:<52} {:>22} {:>18}  {:<11}  status",
        "case", "quantity", "error", "tolerance", "kind"
    );
    for s in sections {
        for c in &s.checks {
            let status = match &c.status {
                Status::Skipped(reason) => format!("SKIPPED: {reason}"),
                // A row without an error value failed for a reason only the note gives (a
                // failed run, a missing data set under CI).
                Status::Fail if c.error == "—" && !c.note.is_empty() => {
                    format!("FAIL: {}", c.note)
                }
                other => other.label().to_string(),
            };
            let _ = writeln!(
                out,
                "{:<28} {:<52} {:>22} {:>18}  {:<11}  {}",
                truncate(&s.id, 28),
                truncate(&c.quantity, 52),
                truncate(&c.error, 22),
                truncate(&c.tolerance, 18),
                c.category.label(),
                status
            );
        }
    }
    let _ = writeln!(
        out,
        "\nreference comparisons: {}\nconsistency checks:    {}",
        count_line(totals(sections, Category::Reference)),
        count_line(totals(sections, Category::Consistency))
    );
    out
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(n.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Tolerance;

    fn section(checks: Vec<Check>) -> Section {
        Section {
            id: "s".into(),
            title: "S".into(),
            short: "s".into(),
            checks,
            ..Section::default()
        }
    }

    fn value(edl: f64, reference: f64, tolerance: Tolerance, category: Category) -> Check {
        let mut c = Check::value("q", "m", Some(edl), reference, "", None, tolerance);
        c.category = category;
        c
    }

    #[test]
    fn consistency_rows_are_counted_apart() {
        let s = section(vec![
            value(100.0, 100.0, Tolerance::Rel(0.01), Category::Reference),
            value(100.0, 100.0, Tolerance::Rel(0.01), Category::Consistency),
            value(150.0, 100.0, Tolerance::Rel(0.01), Category::Consistency),
        ]);
        let r = totals(std::slice::from_ref(&s), Category::Reference);
        let c = totals(std::slice::from_ref(&s), Category::Consistency);
        assert_eq!((r.pass, r.fail), (1, 0));
        assert_eq!((c.pass, c.fail), (1, 1));
        // A failing consistency row still fails the section (and so `validate`).
        assert!(s.failed());
        let md = markdown(std::slice::from_ref(&s), &[], false);
        assert!(
            md.contains("**Reference comparisons: 1 PASS, 0 FAIL"),
            "{md}"
        );
        assert!(md.contains("Consistency checks (not counted above; a FAIL still fails `validate`): 1 PASS, 1 FAIL"), "{md}");
    }

    #[test]
    fn largest_ungated_rows_are_sorted_and_thresholded() {
        let mut a = value(103.0, 100.0, Tolerance::None, Category::Reference);
        a.reason = "small".into();
        let mut b = value(50.0, 100.0, Tolerance::None, Category::Reference);
        b.reason = "half".into();
        let c = value(110.0, 100.0, Tolerance::None, Category::Reference);
        let d = value(300.0, 100.0, Tolerance::None, Category::Consistency);
        let s = section(vec![a, b, c, d]);
        let rows = largest_ungated(std::slice::from_ref(&s));
        let errors: Vec<f64> = rows.iter().map(|u| u.relative_error).collect();
        assert_eq!(errors, vec![-0.5, 0.1]);
        assert_eq!(rows[0].check.reason, "half");
        let md = markdown(std::slice::from_ref(&s), &[], false);
        assert!(md.contains("| -50.00 % | half |"), "{md}");
    }
}
