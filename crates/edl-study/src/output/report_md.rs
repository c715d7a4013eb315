//! summary.md, the Markdown report of a study: provenance, method, parameters, the nominal
//! run, statistics, landing dispersion, envelope checks and constraints with Wilson
//! intervals, the feasible set and optimum of a grid, sensitivity, failed runs, what was left
//! out, and the list of plots.

use std::fmt::Write as _;

use super::Context;
use super::analysis::{Analysis, key_metrics};
use super::format::fmt_sig;
use crate::spec::{Method, Objective};
use crate::stats::{self, QUANTILES};
use crate::table::{ResultTable, Row};

/// The landing points of a study in a few lines (None when its runs report no landing
/// point): as seen from the launch site (`launch_site_spread`), then their dispersion: the
/// mean landing point, σ east/north, the ellipses with their containment, CEP50,
/// CEP95 and the farthest landing ([`crate::dispersion::Dispersion::summary_line`]), then
/// P(outside the recovery zone) and P(in each keep-out zone) with Wilson intervals. Printed by
/// `edl study` and written into summary.md.
pub fn landing_spread(table: &ResultTable, a: &Analysis) -> Option<String> {
    let mut lines: Vec<String> = launch_site_spread(table, a).into_iter().collect();
    if let Some(l) = &a.landing {
        lines.extend(l.summary_lines());
    }
    (!lines.is_empty()).then(|| lines.join("\n"))
}

/// The landing points seen from the launch site, in one line (None without
/// `landing.north_m` and `landing.east_m`, a 3-D ParSim study): mean ± standard deviation of
/// north and east over the completed runs, and the distance from the launch site
/// (`landing.drift_m`) at p50, p95, p99 and its maximum.
fn launch_site_spread(table: &ResultTable, a: &Analysis) -> Option<String> {
    let stat = |name: &str| {
        table
            .metric_index(name)
            .and_then(|k| a.statistics.get(k).cloned().flatten())
    };
    let (north, east) = (stat("landing.north_m")?, stat("landing.east_m")?);
    let mut line = format!(
        "Landing points ({} runs): north {} ± {} m, east {} ± {} m (mean ± standard deviation)",
        north.n,
        fmt_sig(north.mean),
        fmt_sig(north.std),
        fmt_sig(east.mean),
        fmt_sig(east.std)
    );
    if let Some(d) = stat("landing.drift_m") {
        let _ = write!(
            line,
            "; distance from the launch site p50 {} m, p95 {} m, p99 {} m, max {} m",
            fmt_sig(d.quantiles[2]),
            fmt_sig(d.quantiles[3]),
            fmt_sig(d.quantiles[4]),
            fmt_sig(d.max)
        );
    }
    line.push('.');
    Some(line)
}

/// The "Landing dispersion" section of summary.md.
fn landing_section(s: &mut String, table: &ResultTable, a: &Analysis) {
    let Some(l) = &a.landing else {
        if let Some(line) = launch_site_spread(table, a) {
            let _ = writeln!(s, "\n{line}");
        }
        return;
    };
    let _ = writeln!(s, "\n## Landing dispersion\n");
    if let Some(line) = launch_site_spread(table, a) {
        let _ = writeln!(s, "{line}\n");
    }
    let Some(d) = &l.dispersion else {
        let _ = writeln!(
            s,
            "{} landing points: too few for statistics (3 needed).",
            l.points.len()
        );
        return;
    };
    let (lat, lon) = crate::dispersion::mean_degrees(d);
    let (se, sn, rho) = d.std_east_north();
    let _ = writeln!(
        s,
        "{} landing points. Mean landing point {}; in the tangent plane there: σ east {} m, \
         σ north {} m, correlation {rho:+.3}, major axis at {:.1}° from north. CEP50 {} m, CEP95 {} m (empirical, about \
         the mean); farthest landing: run {} at {} m from the mean. dispersion.json has it all; landing.geojson and \
         landing.kml map it.\n",
        d.n,
        crate::dispersion::lat_lon_text(lat, lon),
        fmt_sig(se),
        fmt_sig(sn),
        d.orientation_deg,
        fmt_sig(d.cep50_m),
        fmt_sig(d.cep95_m),
        d.farthest.0,
        fmt_sig(d.farthest.1)
    );
    let _ = writeln!(
        s,
        "| ellipse | semi-major [m] | semi-minor [m] | azimuth of major axis [deg] | normal probability | containment | 95 % CI (Wilson) |\n|---|---|---|---|---|---|---|"
    );
    for e in d.ellipses() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} | {:.4} | {:.4} | [{:.4}, {:.4}] |",
            e.label,
            fmt_sig(e.semi_major_m),
            fmt_sig(e.semi_minor_m),
            e.orientation_deg,
            e.probability,
            e.containment(),
            e.wilson.0,
            e.wilson.1
        );
    }
    let _ = writeln!(
        s,
        "\nWhere the interval of the containment misses the normal probability, the landing cloud is not normal."
    );
    if !l.zones.is_empty() {
        let _ = writeln!(
            s,
            "\n| zone event | count | landings | probability | 95 % CI (Wilson) | runs (first 20) |\n|---|---|---|---|---|---|"
        );
        for z in &l.zones {
            let runs: Vec<String> = z.runs.iter().take(20).map(|r| r.to_string()).collect();
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4} | [{:.4}, {:.4}] | {} |",
                z.label(),
                z.count,
                z.n,
                z.probability(),
                z.wilson.0,
                z.wilson.1,
                runs.join(" ")
            );
        }
    }
}

/// For each string parameter (a Choice of strings, left out of the sensitivity fit): the
/// completed runs and the mean of the key metrics (at most 4) for each of its values.
fn by_string_value(s: &mut String, table: &ResultTable, key: &[usize]) {
    let key: Vec<usize> = key.iter().copied().take(4).collect();
    for j in (0..table.parameters.len()).filter(|&j| table.is_text(j)) {
        let Some(labels) = table.labels[j].as_ref() else {
            continue;
        };
        let _ = writeln!(
            s,
            "\nBy value of `{}` (a string parameter, left out of the sensitivity fit): completed runs and mean of the key metrics.\n",
            table.parameters[j]
        );
        let names: Vec<String> = key
            .iter()
            .map(|&k| format!("`{}`", table.metrics[k]))
            .collect();
        let _ = writeln!(s, "| value | runs | {} |", names.join(" | "));
        let _ = writeln!(s, "|---|---|{}", "---|".repeat(key.len()));
        for (v, label) in labels.iter().enumerate() {
            let rows: Vec<Row<'_>> = table
                .rows()
                .filter(|r| r.is_ok() && r.inputs[j] == v as f64)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let means: Vec<String> = key
                .iter()
                .map(|&k| {
                    let x: Vec<f64> = rows.iter().filter_map(|r| r.value(k)).collect();
                    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
                    if x.is_empty() || !mean.is_finite() {
                        "–".to_string()
                    } else {
                        fmt_sig(mean)
                    }
                })
                .collect();
            let _ = writeln!(
                s,
                "| \"{label}\" | {} | {} |",
                rows.len(),
                means.join(" | ")
            );
        }
    }
}

/// A parameter's value for the report: its string, or the number.
fn input_text(table: &ResultTable, j: usize, x: f64) -> String {
    match table.label(j, x) {
        Some(text) => format!("\"{text}\""),
        None => fmt_sig(x),
    }
}

fn inputs_text(table: &ResultTable, row: Row<'_>) -> String {
    table
        .parameters
        .iter()
        .zip(row.inputs)
        .enumerate()
        .map(|(j, (p, x))| format!("`{p}` = {}", input_text(table, j, *x)))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(crate) fn report(
    ctx: &Context<'_>,
    table: &ResultTable,
    a: &Analysis,
    plots: &[String],
) -> String {
    let spec = ctx.spec;
    let p = ctx.provenance;
    let mut s = String::new();
    let title = if spec.name.is_empty() {
        "edl study"
    } else {
        &spec.name
    };
    let _ = writeln!(s, "# {title}\n");
    let _ = writeln!(s, "| provenance | |\n|---|---|");
    let _ = writeln!(
        s,
        "| edl version | {} |\n| git revision | {} |",
        p.edl_version, p.git_revision
    );
    let _ = writeln!(
        s,
        "| seed | {} |\n| study file hash (FNV-1a 64) | {} |\n| simulator | {} |\n",
        p.seed, p.input_hash, ctx.simulator
    );
    let (failed, all) = a.failures;
    let method = match &spec.method {
        Method::Grid { .. } => format!("full-factorial grid of {all} points"),
        Method::MonteCarlo { runs, seed, .. } => format!("Monte Carlo, {runs} runs, seed {seed}"),
    };
    let _ = writeln!(
        s,
        "Method: {method}. Completed runs: {} of {all}; failed: {failed}.\n",
        all - failed
    );
    let (with_warnings, warnings) = a.warnings;
    let _ = writeln!(
        s,
        "Runs with warnings: {with_warnings} of {all} ({warnings} warnings in all; the `warnings` column of \
         runs.csv counts them per run; the nominal run has {}).\n",
        table.nominal().warnings
    );
    if !ctx.overrides.is_empty() {
        let _ = writeln!(
            s,
            "Case overrides from the command line, in every run: {}.\n",
            ctx.overrides
                .iter()
                .map(|o| format!("`{o}`"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(s, "## Parameters\n\n| parameter | nominal |\n|---|---|");
    for (j, (name, x)) in table
        .parameters
        .iter()
        .zip(table.nominal().inputs)
        .enumerate()
    {
        let _ = writeln!(s, "| `{name}` | {} |", input_text(table, j, *x));
    }
    let _ = writeln!(s, "\n## Nominal run\n");
    if table.nominal().is_ok() {
        let _ = writeln!(s, "| metric | value |\n|---|---|");
        for k in key_metrics(spec, table) {
            if let Some(x) = table.nominal().value(k) {
                let _ = writeln!(s, "| `{}` | {} |", table.metrics[k], fmt_sig(x));
            }
        }
    } else {
        let _ = writeln!(
            s,
            "The nominal run {}: {}",
            table.nominal().status,
            table.nominal().error
        );
    }
    let _ = writeln!(s, "\n## Statistics over the completed runs\n");
    let _ = writeln!(
        s,
        "| metric | n | mean | std | min | p1 | p5 | p50 | p95 | p99 | max |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    let mut constant = 0;
    for (k, st) in a.statistics.iter().enumerate() {
        if let Some(st) = st {
            if st.min == st.max {
                constant += 1;
                continue;
            }
            let q: Vec<String> = st.quantiles.iter().map(|&x| fmt_sig(x)).collect();
            let _ = writeln!(
                s,
                "| `{}` | {} | {} | {} | {} | {} | {} |",
                table.metrics[k],
                st.n,
                fmt_sig(st.mean),
                fmt_sig(st.std),
                fmt_sig(st.min),
                q.join(" | "),
                fmt_sig(st.max)
            );
        }
    }
    let _ = writeln!(
        s,
        "\nQuantiles: {} (type 7, linear between order statistics). {constant} metrics that are the same in every run \
         are left out here; statistics.csv has them all.",
        QUANTILES.map(|q| q.0).join(", ")
    );
    by_string_value(&mut s, table, &key_metrics(spec, table));
    landing_section(&mut s, table, a);
    let _ = writeln!(s, "\n## Envelope checks and constraints\n");
    let _ = writeln!(
        s,
        "| event | count | runs | probability | 95 % CI (Wilson) |\n|---|---|---|---|---|"
    );
    let mut events = vec![("run failed".to_string(), failed, all)];
    events.extend(a.violations.iter().cloned());
    for (label, k, n) in events {
        let (lo, hi) = stats::wilson_interval(k, n);
        let prob = if n > 0 { k as f64 / n as f64 } else { 0.0 };
        let _ = writeln!(
            s,
            "| {label} | {k} | {n} | {:.4} | [{:.4}, {:.4}] |",
            prob, lo, hi
        );
    }
    if matches!(spec.method, Method::Grid { .. }) {
        let _ = writeln!(s, "\n## Feasible set and optimum\n");
        let _ = writeln!(
            s,
            "{} of {all} grid points satisfy every constraint (feasible.csv).\n",
            a.feasible.len()
        );
        match (&spec.objective, a.optimum) {
            (Some(o), Some(i)) => {
                let row = table.row(i);
                let (verb, m) = match o {
                    Objective::Minimize(m) => ("minimising", m),
                    Objective::Maximize(m) => ("maximising", m),
                };
                let k = table.metric_index(m).unwrap_or(0);
                let _ = writeln!(
                    s,
                    "Optimum ({verb} `{m}`): run {}: {}; `{m}` = {}.\n",
                    row.index,
                    inputs_text(table, row),
                    row.value(k).map_or("-".into(), fmt_sig)
                );
                let _ = writeln!(s, "| metric | value |\n|---|---|");
                for k in key_metrics(spec, table) {
                    if let Some(x) = row.value(k) {
                        let _ = writeln!(s, "| `{}` | {} |", table.metrics[k], fmt_sig(x));
                    }
                }
            }
            (Some(o), None) => {
                let _ = writeln!(
                    s,
                    "No feasible point has `{}`: there is no optimum.",
                    o.metric()
                );
            }
            (None, _) => {
                let _ = writeln!(s, "No objective was given.");
            }
        }
    }
    let _ = writeln!(s, "\n## Sensitivity\n");
    let _ = writeln!(
        s,
        "Standardised regression coefficients (SRC, least squares on standardised inputs and output; R² tells how \
         much of the variance the linear model explains) and Spearman rank correlations, ranked by |SRC|. All metrics \
         are in sensitivity.csv.\n"
    );
    for k in key_metrics(spec, table) {
        let entries: Vec<_> = a.sensitivity.iter().filter(|e| e.0 == k).collect();
        if entries.is_empty() {
            continue;
        }
        let _ = writeln!(
            s,
            "### `{}` (R² = {:.3})\n\n| input | SRC | Spearman |\n|---|---|---|",
            table.metrics[k], entries[0].4
        );
        for e in entries {
            let _ = writeln!(
                s,
                "| `{}` | {:+.3} | {:+.3} |",
                table.parameters[e.1], e.2, e.3
            );
        }
        let _ = writeln!(s);
    }
    let failed_rows = || table.rows().filter(|r| !r.is_ok());
    let failed = failed_rows().count();
    if failed > 0 {
        let _ = writeln!(
            s,
            "## Failed runs (first 20 of {failed}; all in runs.csv)\n"
        );
        for r in failed_rows().take(20) {
            let _ = writeln!(
                s,
                "- run {} ({}): {}; {}",
                r.index,
                r.status,
                inputs_text(table, r),
                r.error.replace('\n', " ")
            );
        }
        let _ = writeln!(s);
    }
    if !a.notes.is_empty() {
        let _ = writeln!(s, "## Left out\n");
        for n in &a.notes {
            let _ = writeln!(s, "- {n}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Plots\n");
    for p in plots {
        let _ = writeln!(s, "- [{p}]({p})");
    }
    s
}
