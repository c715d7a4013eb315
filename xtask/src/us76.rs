//! US Standard Atmosphere 1976: edl-atmos against the reference table and the published levels.
//!
//! Data from `EDL_US76_DIR` (never copied into the repository): `reference_table.csv` (an
//! independent computation from the standard's equations, 0–1000 km) and
//! `published_levels.csv` (the standard's Table I at selected altitudes, as transcribed).
//! Tolerances are those of issue 2: against the reference table pressure and density within
//! 1e-5 relative below 86 km and 0.2 % from 86 to 1000 km, temperature within 0.01 K; against
//! the published levels 1e-4 relative below 86 km and 0.2 % above. As in the wording,
//! 86 km itself belongs to the upper band ("from 86 to 1000 km"). The files, the bands, the error
//! measures and the gates are edl-validation's ([`edl_validation::us76`],
//! [`edl_validation::gates`]), which edl-atmos's reference tests assert too.

use std::path::Path;

use anyhow::{Context, Result};
use edl_atmos::Us76;
use edl_validation::gates::US76_TABLE_TEMPERATURE_K;
use edl_validation::us76::{
    Band, PUBLISHED_LEVELS, PUBLISHED_QUANTITIES, REFERENCE_TABLE, Worst, evaluate,
    published_errors, read_published_levels, read_reference_table, table_errors,
};

use crate::model::{CaseResult, Check, Plot, Section, Tolerance, num};
use crate::plot::{Panel, Series, render};

/// Runs the US76 comparison. `dir` is `EDL_US76_DIR` (None when unset).
pub fn run(dir: Option<&Path>) -> CaseResult {
    let mut section = Section {
        id: "us76".into(),
        title: "US Standard Atmosphere 1976 (edl-atmos `Us76`)".into(),
        short: "US76".into(),
        case_files: vec![],
        source: "NOAA-S/T 76-1562 (NASA-TM-X-74335). `reference_table.csv`: the standard's \
                 equations computed independently (closed-form layers to 86 km, species \
                 number-density integration above), 500 m / 100 m / 1 km steps; \
                 `published_levels.csv`: the standard's Table I at 26 altitudes as transcribed. \
                 Both read from `EDL_US76_DIR` at run time."
            .into(),
        description: "Every row of both files is evaluated with `Us76::new()` at its geometric \
                      altitude; the table shows the largest error per altitude band and where it \
                      occurs. Gates from issue 2."
            .into(),
        ..Section::default()
    };
    let Some(dir) = dir else {
        let ci = edl_validation::data_set::ci();
        let reason =
            "set EDL_US76_DIR to the folder with reference_table.csv and published_levels.csv";
        for q in [
            "reference table, below 86 km",
            "reference table, 86–1000 km",
            "published levels",
        ] {
            section
                .checks
                .push(Check::skipped(q, &Tolerance::None, "", reason, ci));
        }
        section.notes.push(if ci {
            format!("FAIL (`CI` is set, the data set is missing): {reason}.")
        } else {
            format!("SKIPPED: {reason}.")
        });
        return CaseResult {
            sections: vec![section],
            plots: vec![],
        };
    };
    match compare(dir, &mut section) {
        Ok(plots) => CaseResult {
            sections: vec![section],
            plots,
        },
        Err(e) => {
            section
                .checks
                .push(Check::failed_run("US76 comparison", &format!("{e:#}")));
            CaseResult {
                sections: vec![section],
                plots: vec![],
            }
        }
    }
}

fn compare(dir: &Path, section: &mut Section) -> Result<Vec<Plot>> {
    let atmosphere = Us76::new();
    let table = read_reference_table(dir)?;

    // [band][quantity]: T (K abs), p rel, rho rel, a rel, M rel.
    let mut worst = [[Worst::default(); 5]; 2];
    let mut curve_t = Vec::new();
    let mut curve_p = Vec::new();
    let mut curve_rho = Vec::new();
    let mut failures = 0usize;
    for row in &table {
        let band = Band::of(row.altitude_m).index();
        match evaluate(&atmosphere, row.altitude_m) {
            Some(s) => {
                let e = table_errors(&s, &row.values);
                for (k, ek) in e.iter().enumerate() {
                    worst[band][k].add(*ek, row.altitude_m);
                }
                let km = row.altitude_km;
                curve_t.push((km, e[0] / row.values.temperature_k));
                curve_p.push((km, e[1]));
                curve_rho.push((km, e[2]));
            }
            None => {
                failures += 1;
                for w in &mut worst[band] {
                    w.add(f64::INFINITY, row.altitude_m);
                }
            }
        }
    }
    let where_ = |w: &Worst| {
        format!(
            "worst at {} km, {} rows",
            num(w.altitude_m / 1000.0),
            w.count
        )
    };
    let label = REFERENCE_TABLE;
    for band in [Band::Lower, Band::Upper] {
        let (b, name, tol) = (band.index(), band.name(), band.table_tolerance());
        let w = &worst[b];
        section.checks.push(Check::metric(
            &format!("table: temperature |ΔT|, {name}"),
            "K",
            Some(w[0].error),
            label,
            Some(US76_TABLE_TEMPERATURE_K),
            &where_(&w[0]),
        ));
        section.checks.push(Check::metric(
            &format!("table: pressure |Δp/p|, {name}"),
            "",
            Some(w[1].error),
            label,
            Some(tol),
            &where_(&w[1]),
        ));
        section.checks.push(Check::metric(
            &format!("table: density |Δρ/ρ|, {name}"),
            "",
            Some(w[2].error),
            label,
            Some(tol),
            &where_(&w[2]),
        ));
        let a_note = if b == 0 {
            where_(&w[3])
        } else {
            format!(
                "{}; above 86 km the standard defines no speed of sound, the table uses √(1.4 p/ρ)",
                where_(&w[3])
            )
        };
        section.checks.push(Check::metric(
            &format!("table: speed of sound |Δa/a|, {name}"),
            "",
            Some(w[3].error),
            label,
            None,
            &a_note,
        ));
        section.checks.push(Check::metric(
            &format!("table: mean molar mass |ΔM/M|, {name}"),
            "",
            Some(w[4].error),
            label,
            None,
            &where_(&w[4]),
        ));
    }
    if failures > 0 {
        section.checks.push(Check::failed_run(
            "reference table rows evaluated",
            &format!("{failures} altitudes returned an error"),
        ));
    }

    // Published levels.
    let levels = read_published_levels(dir)?;
    let mut level_points: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
    let mut lworst = [[Worst::default(); 4]; 2];
    for row in &levels {
        let band = Band::of(row.altitude_m).index();
        let state = evaluate(&atmosphere, row.altitude_m);
        let errors = published_errors(state.as_ref(), &row.values);
        for (k, e) in errors.iter().enumerate() {
            let Some(e) = *e else {
                continue; // empty = not checked
            };
            lworst[band][k].add(e, row.altitude_m);
            if k == 1 {
                level_points[0].push((row.altitude_km, e));
            } else if k == 2 {
                level_points[1].push((row.altitude_km, e));
            }
        }
    }
    let label = PUBLISHED_LEVELS;
    for band in [Band::Lower, Band::Upper] {
        let (b, name, tol) = (band.index(), band.name(), band.published_tolerance());
        for (k, q) in PUBLISHED_QUANTITIES.iter().enumerate() {
            let w = &lworst[b][k];
            if w.count == 0 {
                continue;
            }
            section.checks.push(Check::metric(
                &format!("published: {q}, {name}"),
                "",
                Some(w.error),
                label,
                Some(tol),
                &format!(
                    "worst at {} km, {} levels",
                    num(w.altitude_m / 1000.0),
                    w.count
                ),
            ));
        }
    }

    for c in &mut section.checks {
        let band = if c.quantity.ends_with(Band::Lower.name()) {
            Band::Lower.name()
        } else {
            Band::Upper.name()
        };
        if c.quantity.starts_with("table: ") {
            c.group = Some(format!("reference table, {band}: |ΔT|, |Δp/p|, |Δρ/ρ|"));
        } else if c.quantity.starts_with("published: ") {
            c.group = Some(format!("published levels, {band}: T, p, ρ, a (relative)"));
        }
    }
    let panel = Panel {
        title:
            "US76: edl-atmos relative error against the reference table and the published levels"
                .into(),
        x_label: "geometric altitude [km]".into(),
        y_label: "relative error".into(),
        log_y: true,
        series: vec![
            Series::line("|Δp/p| vs reference table", floor(curve_p)),
            Series::line("|Δρ/ρ| vs reference table", floor(curve_rho)),
            Series::line("|ΔT/T| vs reference table", floor(curve_t)),
            Series::markers("|Δp/p| vs published levels", floor(level_points[0].clone())),
            Series::markers("|Δρ/ρ| vs published levels", floor(level_points[1].clone())),
        ],
    };
    let svg = render(&[panel], 1000, 520).context("US76 plot")?;
    let file = "us76_relative_error.svg".to_string();
    section.plots.push((
        file.clone(),
        "Relative error of pressure, density and temperature over altitude (errors below 1e-16 drawn at 1e-16).".into(),
    ));
    section.notes.push(
        "Speed of sound and mean molar mass are shown for information (issue 2 gates T, p and ρ \
         against the reference table, and every published value)."
            .into(),
    );
    Ok(vec![Plot { file, svg }])
}

/// Errors of exactly zero cannot be drawn on a log axis: draw them at 1e-16.
fn floor(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points
        .into_iter()
        .map(|(x, y)| (x, if y.is_finite() { y.max(1e-16) } else { y }))
        .collect()
}
