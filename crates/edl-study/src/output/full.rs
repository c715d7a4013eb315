//! The complete outputs of a study (what a single machine writes, and what a merge of shards
//! writes byte for byte): the CSVs, statistics.csv, violations.csv, sensitivity.csv,
//! feasible.csv of a grid, the plots, the landing outputs, summary.md and report.html
//! ([`crate::report_html`]; left out on request, [`write_full`]).

use std::fmt::Write as _;
use std::path::Path;

use super::Context;
use super::analysis::{Analysis, analyse_with, key_metrics};
use super::files::{create_dir, write_atomic};
use super::format::csv_field;
use super::report_md::report;
use super::shard::{write_csvs, write_rows};
use crate::error::StudyError;
use crate::spec::Method;
use crate::stats;
use crate::table::{ResultTable, RowSet, num};

/// Writes the complete outputs of a study (what a single machine writes), report.html only
/// when `html_report` (`edl study --no-report` leaves it out; nothing else changes).
pub fn write_full(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
    html_report: bool,
) -> Result<Analysis, StudyError> {
    create_dir(dir)?;
    // runs.csv and nominal.csv are written while the analysis runs (both deterministic).
    let (analysis, written) = rayon::join(
        || analyse_with(ctx.spec, table, ctx.geo),
        || write_csvs(dir, ctx, table),
    );
    written?;
    let line = ctx.provenance.line();

    let mut s = format!("# {line}\nmetric,n,mean,std,min,p1,p5,p50,p95,p99,max\n");
    for (k, st) in analysis.statistics.iter().enumerate() {
        if let Some(st) = st {
            let _ = write!(
                s,
                "{},{},{},{},{}",
                csv_field(&table.metrics[k]),
                st.n,
                num(st.mean),
                num(st.std),
                num(st.min)
            );
            for q in st.quantiles {
                let _ = write!(s, ",{}", num(q));
            }
            let _ = writeln!(s, ",{}", num(st.max));
        }
    }
    write_atomic(&dir.join("statistics.csv"), s.as_bytes())?;

    let mut v = format!("# {line}\nevent,count,runs,probability,ci95_low,ci95_high\n");
    let (failed, all) = analysis.failures;
    let mut push = |label: &str, k: usize, n: usize| {
        let (lo, hi) = stats::wilson_interval(k, n);
        let p = if n > 0 { k as f64 / n as f64 } else { 0.0 };
        let _ = writeln!(
            v,
            "{},{k},{n},{},{},{}",
            csv_field(label),
            num(p),
            num(lo),
            num(hi)
        );
    };
    push("run failed", failed, all);
    for (label, k, n) in &analysis.violations {
        push(label, *k, *n);
    }
    write_atomic(&dir.join("violations.csv"), v.as_bytes())?;

    let mut t = format!("# {line}\nmetric,rank,input,src,spearman,r_squared\n");
    let mut rank = 0;
    let mut last = usize::MAX;
    for &(k, j, src, rho, r2) in &analysis.sensitivity {
        rank = if k == last { rank + 1 } else { 1 };
        last = k;
        let _ = writeln!(
            t,
            "{},{rank},{},{},{},{}",
            csv_field(&table.metrics[k]),
            csv_field(&table.parameters[j]),
            num(src),
            num(rho),
            num(r2)
        );
    }
    write_atomic(&dir.join("sensitivity.csv"), t.as_bytes())?;

    if matches!(ctx.spec.method, Method::Grid { .. }) {
        let rows = RowSet::Positions(&analysis.feasible);
        write_rows(&dir.join("feasible.csv"), &line, table, rows)?;
    }
    let mut analysis = analysis;
    // The study's plots and its landing outputs are independent: drawn at the same time.
    let (written, landing) = rayon::join(
        || crate::plots::write_plots(dir, ctx, table, &key_metrics(ctx.spec, table), &analysis),
        || crate::landing_outputs::write(dir, ctx, table, &analysis),
    );
    let (written, (landing_files, landing_notes)) = (written?, landing?);
    let mut plots = written.plots;
    analysis.notes.extend(written.notes);
    analysis.notes.extend(landing_notes);
    plots.extend(landing_files);
    write_atomic(
        &dir.join("summary.md"),
        report(ctx, table, &analysis, &plots).as_bytes(),
    )?;
    if html_report {
        let html = crate::report_html::study_report(
            dir,
            ctx.spec,
            ctx.simulator,
            table,
            &analysis,
            ctx.provenance,
        );
        crate::report_html::write(dir, &html)?;
    }
    write_atomic(&dir.join("study.ron"), ctx.text.as_bytes())?;
    Ok(analysis)
}
