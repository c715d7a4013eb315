//! `report.html`: one self-contained page per run and per study, to read in any browser
//! without network access or scripts, and to print.
//!
//! Every plot is inlined as SVG (the `<?xml …?>` prolog, if any, dropped); the styles are one
//! inline `<style>` with a print section (A4, no shadows, a plot never split across pages).
//! Sections: the title (the case's or study's name); a summary table; the envelope checks
//! coloured pass (green) or fail (red) with their margins; for a flight the hand-off (what
//! ended the free fall, the state and attitude then, the deployment check); the events (run) or
//! the analysis tables (study: statistics of the key metrics with labels and units, the probability of each
//! violation with its 95 % Wilson interval, the optimum of a grid, the landing spread); the
//! warnings; what was left out and why; every plot; and the provenance (edl version, git
//! revision, input hash, seed). Text is escaped (`&`, `<`, `>`, `"`); numbers go through
//! `output::fmt_sig`. Nothing time- or machine-dependent is written, so the page is
//! as reproducible as the other outputs.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::StudyError;
use crate::labels::with_unit;
use crate::output::{Analysis, fmt_sig, key_metrics, landing_spread, write_atomic};
use crate::provenance::Provenance;
use crate::spec::{Method, StudyFile};
use crate::stats::wilson_interval;
use crate::table::ResultTable;

/// The page's style sheet (screen and print).
const CSS: &str = "body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}\
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:.25em .6em;text-align:left}\
th{background:#eee}td.n{text-align:right;font-variant-numeric:tabular-nums}\
tr.pass td.s{background:#d8f0d8;color:#05550a;font-weight:bold}tr.fail td.s{background:#f8d0d0;color:#8a0000;font-weight:bold}\
figure{margin:1em 0;page-break-inside:avoid;break-inside:avoid}figure svg{max-width:100%;height:auto;display:block}\
figcaption{font-size:.85em;color:#555}ul.notes li{color:#555}\
@media print{body{max-width:none;margin:0}@page{size:A4;margin:15mm}h2{page-break-after:avoid}a{color:inherit}}";

/// `text` escaped for HTML.
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            c => s.push(c),
        }
    }
    s
}

/// A page under construction.
struct Page {
    html: String,
}

impl Page {
    fn new(title: &str) -> Self {
        let t = escape(title);
        Page {
            html: format!(
                "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n\
                 <style>{CSS}</style>\n</head>\n<body>\n<h1>{t}</h1>\n"
            ),
        }
    }

    fn h2(&mut self, text: &str) {
        let _ = writeln!(self.html, "<h2>{}</h2>", escape(text));
    }

    fn p(&mut self, text: &str) {
        let _ = writeln!(self.html, "<p>{}</p>", escape(text));
    }

    /// A table: header cells and rows of (row class, cells); a cell starting with a digit,
    /// a sign or a bracket is right-aligned, the status cell (`pass`/`fail`) coloured.
    fn table(&mut self, head: &[&str], rows: &[(Option<bool>, Vec<String>)]) {
        self.html.push_str("<table>\n<tr>");
        for h in head {
            let _ = write!(self.html, "<th>{}</th>", escape(h));
        }
        self.html.push_str("</tr>\n");
        for (pass, cells) in rows {
            let class = match pass {
                Some(true) => " class=\"pass\"",
                Some(false) => " class=\"fail\"",
                None => "",
            };
            let _ = write!(self.html, "<tr{class}>");
            for c in cells {
                let kind = if c == "pass" || c == "fail" {
                    " class=\"s\""
                } else if c.starts_with(|ch: char| ch.is_ascii_digit() || "+-−[".contains(ch)) {
                    " class=\"n\""
                } else {
                    ""
                };
                let _ = write!(self.html, "<td{kind}>{}</td>", escape(c));
            }
            self.html.push_str("</tr>\n");
        }
        self.html.push_str("</table>\n");
    }

    fn list(&mut self, items: &[String], class: &str) {
        let _ = writeln!(self.html, "<ul class=\"{class}\">");
        for i in items {
            let _ = writeln!(self.html, "<li>{}</li>", escape(i));
        }
        self.html.push_str("</ul>\n");
    }

    /// Every plot of `dir` named in `names`, inlined (a file that cannot be read is noted).
    fn plots(&mut self, dir: &Path, names: &[String]) {
        self.h2("Plots");
        for name in names {
            match std::fs::read_to_string(dir.join(name)) {
                Ok(svg) => {
                    let svg = match svg.find("<svg") {
                        Some(at) => &svg[at..],
                        None => continue,
                    };
                    let _ = writeln!(
                        self.html,
                        "<figure>\n{svg}\n<figcaption>{}</figcaption>\n</figure>",
                        escape(name)
                    );
                }
                Err(e) => self.p(&format!("{name} could not be read: {e}")),
            }
        }
    }

    fn provenance(&mut self, p: &Provenance, extra: &[(&str, String)]) {
        self.h2("Provenance");
        let mut rows = vec![
            (None, vec!["edl version".to_string(), p.edl_version.clone()]),
            (
                None,
                vec!["git revision".to_string(), p.git_revision.clone()],
            ),
            (
                None,
                vec!["input hash (FNV-1a 64)".to_string(), p.input_hash.clone()],
            ),
            (None, vec!["seed".to_string(), p.seed.to_string()]),
        ];
        rows.extend(
            extra
                .iter()
                .map(|(k, v)| (None, vec![(*k).to_string(), v.clone()])),
        );
        self.table(&["", ""], &rows);
    }

    fn finish(mut self) -> String {
        self.html.push_str("</body>\n</html>\n");
        self.html
    }
}

/// The SVG files of `dir` (sorted by name).
fn svg_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    names.sort();
    names
}

/// The numbers of a ParSim or TumSim summary worth a table: its top-level numbers and those
/// of `landing`, `initial`, `max_speed` (key, value).
fn summary_numbers(summary: &serde_json::Value) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    let Some(map) = summary.as_object() else {
        return out;
    };
    for (k, v) in map {
        match v {
            serde_json::Value::Number(n) => out.extend(n.as_f64().map(|x| (k.clone(), x))),
            serde_json::Value::Object(inner)
                if ["landing", "initial", "max_speed", "end"].contains(&k.as_str()) =>
            {
                for (ik, iv) in inner {
                    if let Some(x) = iv.as_f64() {
                        out.push((format!("{k}.{ik}"), x));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// The rows of a table: each with its pass/fail colour (none: uncoloured) and its cells.
type Rows = Vec<(Option<bool>, Vec<String>)>;

/// One limit check (ParSim's `LimitCheck` or `RangeCheck` as JSON: `value`, `limit` or
/// `min`/`max`, `margin`, `pass`): its pass flag and the cells check, value, allowed, margin,
/// status.
fn check_row(
    check: &str,
    c: &serde_json::Map<String, serde_json::Value>,
) -> (Option<bool>, Vec<String>) {
    let num = |k: &str| c.get(k).and_then(serde_json::Value::as_f64);
    let pass = c.get("pass").and_then(serde_json::Value::as_bool);
    let limits = match (num("limit"), num("min"), num("max")) {
        (Some(l), _, _) => format!("≤ {}", fmt_sig(l)),
        (None, Some(a), Some(b)) => format!("[{}, {}]", fmt_sig(a), fmt_sig(b)),
        _ => "–".to_string(),
    };
    let status = match pass {
        Some(true) => "pass",
        Some(false) => "fail",
        None => "–",
    };
    (
        pass,
        vec![
            check.replace('_', " "),
            num("value").map_or("–".into(), fmt_sig),
            limits,
            num("margin").map_or("–".into(), fmt_sig),
            status.to_string(),
        ],
    )
}

/// The envelope checks of a ParSim summary: (stage, check, value, limits, margin, pass).
fn envelope_rows(summary: &serde_json::Value) -> Rows {
    let mut rows = Vec::new();
    for stage in summary
        .get("stages")
        .and_then(|s| s.as_array())
        .into_iter()
        .flatten()
    {
        let name = stage
            .get("name")
            .and_then(|n| n.as_str())
            .unwrap_or("stage");
        let Some(env) = stage.get("envelope").and_then(|e| e.as_object()) else {
            continue;
        };
        for (check, c) in env {
            let Some(c) = c.as_object() else { continue };
            let (pass, mut cells) = check_row(check, c);
            cells.insert(0, name.to_string());
            rows.push((pass, cells));
        }
    }
    rows
}

/// The hand-off of a flight's summary (`handoff`, edl-flight): what ended the free fall, the
/// state and attitude then, and the deployment check's rows (check, value, limit, margin,
/// pass). `None` for a summary without a hand-off.
fn handoff_rows(summary: &serde_json::Value) -> Option<(Rows, Rows)> {
    let h = summary.get("handoff")?.as_object()?;
    let num = |k: &str| h.get(k).and_then(serde_json::Value::as_f64);
    let mut state = vec![(
        None,
        vec![
            "ended by".to_string(),
            h.get("reason")
                .and_then(|r| r.as_str())
                .unwrap_or("–")
                .replace('_', " "),
        ],
    )];
    for key in [
        "time_s",
        "altitude_m",
        "speed_m_s",
        "mach",
        "dynamic_pressure_Pa",
        "bay_flow_angle_deg",
        "alpha_total_deg",
        "rate_deg_s",
    ] {
        if let Some(x) = num(key) {
            state.push((None, vec![with_unit(key), fmt_sig(x)]));
        }
    }
    let checks = h
        .get("deployment")
        .and_then(|d| d.as_object())
        .into_iter()
        .flatten()
        .filter_map(|(check, c)| Some(check_row(check, c.as_object()?)))
        .collect();
    Some((state, checks))
}

/// The report of a single run (module docs), from its summary (with provenance), its events
/// (label, time \[s\]) and the plots written into `dir`.
pub fn run_report(
    dir: &Path,
    name: &str,
    simulator: &str,
    summary: &serde_json::Value,
    events: &[(String, f64)],
    provenance: &Provenance,
) -> String {
    let title = if name.is_empty() {
        format!("edl {simulator} run")
    } else {
        name.to_string()
    };
    let mut page = Page::new(&title);
    page.h2("Summary");
    let rows: Rows = summary_numbers(summary)
        .into_iter()
        .map(|(k, x)| (None, vec![with_unit(&k), fmt_sig(x)]))
        .collect();
    page.table(&["quantity", "value"], &rows);
    let envelope = envelope_rows(summary);
    if !envelope.is_empty() {
        page.h2("Envelope checks");
        page.table(
            &["stage", "check", "value", "allowed", "margin", "status"],
            &envelope,
        );
    }
    if let Some((state, checks)) = handoff_rows(summary) {
        page.h2("Hand-off");
        page.table(&["quantity", "value"], &state);
        if !checks.is_empty() {
            page.table(
                &["deployment check", "value", "allowed", "margin", "status"],
                &checks,
            );
        }
    }
    page.h2("Events");
    let rows: Rows = events
        .iter()
        .map(|(l, t)| (None, vec![l.clone(), fmt_sig(*t)]))
        .collect();
    page.table(&["event", "time [s]"], &rows);
    page.h2("Warnings");
    let warnings: Vec<String> = summary
        .get("warnings")
        .and_then(|w| w.as_array())
        .into_iter()
        .flatten()
        .map(|w| match w.as_str() {
            Some(s) => s.to_string(),
            None => w.to_string(),
        })
        .collect();
    if warnings.is_empty() {
        page.p("None.");
    } else {
        page.list(&warnings, "warnings");
    }
    page.plots(dir, &svg_files(dir));
    page.provenance(provenance, &[("simulator", simulator.to_string())]);
    page.finish()
}

/// The report of a study (module docs), from its table and analysis and the plots written
/// into `dir`.
pub fn study_report(
    dir: &Path,
    spec: &StudyFile,
    simulator: &str,
    table: &ResultTable,
    a: &Analysis,
    provenance: &Provenance,
) -> String {
    let title = if spec.name.is_empty() {
        "edl study"
    } else {
        &spec.name
    };
    let mut page = Page::new(title);
    page.h2("Summary");
    let (failed, all) = a.failures;
    let method = match &spec.method {
        Method::Grid { .. } => format!("full-factorial grid of {all} points"),
        Method::MonteCarlo { runs, seed, .. } => format!("Monte Carlo, {runs} runs, seed {seed}"),
    };
    page.table(
        &["", ""],
        &[
            (None, vec!["method".into(), method]),
            (None, vec!["simulator".into(), simulator.to_string()]),
            (
                None,
                vec![
                    "completed runs".into(),
                    format!("{} of {all}", all - failed),
                ],
            ),
            (None, vec!["failed runs".into(), failed.to_string()]),
            (
                None,
                vec![
                    "runs with warnings".into(),
                    format!("{} ({} warnings)", a.warnings.0, a.warnings.1),
                ],
            ),
        ],
    );
    page.h2("Envelope checks and constraints");
    let rows: Rows = a
        .violations
        .iter()
        .map(|(label, k, n)| {
            let (lo, hi) = wilson_interval(*k, *n);
            let p = if *n > 0 { *k as f64 / *n as f64 } else { 0.0 };
            (
                Some(*k == 0),
                vec![
                    label.clone(),
                    k.to_string(),
                    n.to_string(),
                    format!("{p:.4}"),
                    format!("[{lo:.4}, {hi:.4}]"),
                    if *k == 0 {
                        "pass".into()
                    } else {
                        "fail".into()
                    },
                ],
            )
        })
        .collect();
    page.table(
        &[
            "event",
            "violating runs",
            "completed runs",
            "probability",
            "95 % CI (Wilson)",
            "status",
        ],
        &rows,
    );
    page.h2("Key metrics");
    let rows: Rows = key_metrics(spec, table)
        .into_iter()
        .filter_map(|k| {
            let st = a.statistics.get(k).cloned().flatten()?;
            let nominal = table.nominal().value(k).map_or("–".into(), fmt_sig);
            Some((
                None,
                vec![
                    with_unit(&table.metrics[k]),
                    nominal,
                    fmt_sig(st.mean),
                    fmt_sig(st.std),
                    fmt_sig(st.quantiles[1]),
                    fmt_sig(st.quantiles[2]),
                    fmt_sig(st.quantiles[3]),
                    fmt_sig(st.max),
                ],
            ))
        })
        .collect();
    page.table(
        &[
            "metric", "nominal", "mean", "std", "p5", "p50", "p95", "max",
        ],
        &rows,
    );
    if let (Some(o), Method::Grid { .. }) = (&spec.objective, &spec.method) {
        page.h2("Optimum");
        match a.optimum {
            Some(i) => {
                let row = table.row(i);
                let mut rows: Rows = table
                    .parameters
                    .iter()
                    .zip(row.inputs)
                    .map(|(p, x)| (None, vec![with_unit(p), fmt_sig(*x)]))
                    .collect();
                if let Some(x) = table.metric_index(o.metric()).and_then(|k| row.value(k)) {
                    rows.push((Some(true), vec![with_unit(o.metric()), fmt_sig(x)]));
                }
                page.p(&format!(
                    "Run {} of the {} feasible grid points:",
                    row.index,
                    a.feasible.len()
                ));
                page.table(&["", "value"], &rows);
            }
            None => page.p("No feasible grid point: there is no optimum."),
        }
    }
    if let Some(text) = landing_spread(table, a) {
        page.h2("Landing dispersion");
        page.list(
            &text.lines().map(str::to_string).collect::<Vec<_>>(),
            "landing",
        );
    }
    page.h2("Warnings and notes");
    let mut notes = vec![format!(
        "{} of {all} runs had warnings ({} in all); the nominal run had {}.",
        a.warnings.0,
        a.warnings.1,
        table.nominal().warnings
    )];
    notes.extend(a.notes.iter().cloned());
    page.list(&notes, "notes");
    page.plots(dir, &svg_files(dir));
    page.provenance(provenance, &[]);
    page.finish()
}

/// Writes `report.html` into `dir`.
pub fn write(dir: &Path, html: &str) -> Result<(), StudyError> {
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pages_escape_text_and_colour_checks() {
        assert_eq!(
            escape("a < b & \"c\" > d"),
            "a &lt; b &amp; &quot;c&quot; &gt; d"
        );
        let mut page = Page::new("T <1>");
        page.table(
            &["check", "status"],
            &[(Some(false), vec!["force".into(), "fail".into()])],
        );
        let html = page.finish();
        assert!(html.contains("<title>T &lt;1&gt;</title>"));
        assert!(html.contains("<tr class=\"fail\"><td>force</td><td class=\"s\">fail</td></tr>"));
        assert!(html.ends_with("</html>\n") && !html.contains("<script"));
    }
}
