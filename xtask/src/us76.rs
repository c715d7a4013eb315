//! US Standard Atmosphere 1976: edl-atmos against the reference table and the published levels.
//!
//! Data from `EDL_US76_DIR` (never copied into the repository): `reference_table.csv` (an
//! independent computation from the standard's equations, 0–1000 km) and
//! `published_levels.csv` (the standard's Table I at selected altitudes, as transcribed).
//! Tolerances are those of issue 2: against the reference table pressure and density within
//! 1e-5 relative below 86 km and 0.2 % from 86 to 1000 km, temperature within 0.01 K; against
//! the published levels 1e-4 relative below 86 km and 0.2 % above. As in the wording,
//! 86 km itself belongs to the upper band ("from 86 to 1000 km").

use std::path::Path;

use anyhow::{Context, Result};
use edl_atmos::{Atmosphere, Us76};

use crate::model::{CaseResult, Check, Plot, Section, Tolerance, num};
use crate::plot::{Panel, Series, render};
use crate::util::read_csv_numeric;

const LOWER_TOP_M: f64 = 86_000.0;

#[derive(Clone, Copy, Debug, Default)]
struct Worst {
    error: f64,
    altitude_m: f64,
    count: usize,
}

impl Worst {
    fn add(&mut self, error: f64, altitude_m: f64) {
        self.count += 1;
        // A NaN error counts as infinitely bad.
        let e = if error.is_nan() { f64::INFINITY } else { error };
        if e > self.error || self.count == 1 {
            self.error = e;
            self.altitude_m = altitude_m;
        }
    }
}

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
        let ci = crate::util::ci();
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

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn compare(dir: &Path, section: &mut Section) -> Result<Vec<Plot>> {
    let atmosphere = Us76::new();
    let table = read_csv_numeric(&dir.join("reference_table.csv"))?;
    let z = table.column("altitude_m")?;
    let t = table.column("temperature_K")?;
    let p = table.column("pressure_Pa")?;
    let rho = table.column("density_kg_m3")?;
    let m = table.column("molar_mass_kg_mol")?;
    let a = table.column("speed_of_sound_m_s")?;

    // [band][quantity]: T (K abs), p rel, rho rel, a rel, M rel.
    let mut worst = [[Worst::default(); 5]; 2];
    let mut curve_t = Vec::new();
    let mut curve_p = Vec::new();
    let mut curve_rho = Vec::new();
    let mut failures = 0usize;
    for i in 0..z.len() {
        let band = usize::from(z[i] >= LOWER_TOP_M);
        match atmosphere.state(z[i]) {
            Ok(s) => {
                let e = [
                    (s.temperature_k - t[i]).abs(),
                    rel(s.pressure_pa, p[i]),
                    rel(s.density_kg_m3, rho[i]),
                    rel(s.speed_of_sound_m_s, a[i]),
                    rel(s.molar_mass_kg_mol, m[i]),
                ];
                for (k, ek) in e.iter().enumerate() {
                    worst[band][k].add(*ek, z[i]);
                }
                let km = z[i] / 1000.0;
                curve_t.push((km, e[0] / t[i]));
                curve_p.push((km, e[1]));
                curve_rho.push((km, e[2]));
            }
            Err(_) => {
                failures += 1;
                for w in &mut worst[band] {
                    w.add(f64::INFINITY, z[i]);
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
    let label = "reference_table.csv";
    let bands = [("below 86 km", 1e-5), ("86–1000 km", 2e-3)];
    for (b, (name, tol)) in bands.iter().enumerate() {
        let w = &worst[b];
        section.checks.push(Check::metric(
            &format!("table: temperature |ΔT|, {name}"),
            "K",
            Some(w[0].error),
            label,
            Some(0.01),
            &where_(&w[0]),
        ));
        section.checks.push(Check::metric(
            &format!("table: pressure |Δp/p|, {name}"),
            "",
            Some(w[1].error),
            label,
            Some(*tol),
            &where_(&w[1]),
        ));
        section.checks.push(Check::metric(
            &format!("table: density |Δρ/ρ|, {name}"),
            "",
            Some(w[2].error),
            label,
            Some(*tol),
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
    let levels = read_csv_numeric(&dir.join("published_levels.csv"))?;
    let lz = levels.column("altitude_km")?;
    let cols = [
        ("temperature_K", "temperature |ΔT/T|"),
        ("pressure_Pa", "pressure |Δp/p|"),
        ("density_kg_m3", "density |Δρ/ρ|"),
        ("speed_of_sound_m_s", "speed of sound |Δa/a|"),
    ];
    let mut level_points: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
    let mut lworst = [[Worst::default(); 4]; 2];
    for (i, z_km) in lz.iter().enumerate() {
        let zm = z_km * 1000.0;
        let band = usize::from(zm >= LOWER_TOP_M);
        let state = atmosphere.state(zm).ok();
        for (k, (col, _)) in cols.iter().enumerate() {
            let v = levels.column(col)?[i];
            if v.is_nan() {
                continue; // empty = not checked
            }
            let e = match &state {
                Some(s) => {
                    let mine = [
                        s.temperature_k,
                        s.pressure_pa,
                        s.density_kg_m3,
                        s.speed_of_sound_m_s,
                    ][k];
                    rel(mine, v)
                }
                None => f64::INFINITY,
            };
            lworst[band][k].add(e, zm);
            if k == 1 {
                level_points[0].push((*z_km, e));
            } else if k == 2 {
                level_points[1].push((*z_km, e));
            }
        }
    }
    let label = "published_levels.csv";
    let bands = [("below 86 km", 1e-4), ("86–1000 km", 2e-3)];
    for (b, (name, tol)) in bands.iter().enumerate() {
        for (k, (_, q)) in cols.iter().enumerate() {
            let w = &lworst[b][k];
            if w.count == 0 {
                continue;
            }
            section.checks.push(Check::metric(
                &format!("published: {q}, {name}"),
                "",
                Some(w.error),
                label,
                Some(*tol),
                &format!(
                    "worst at {} km, {} levels",
                    num(w.altitude_m / 1000.0),
                    w.count
                ),
            ));
        }
    }

    for c in &mut section.checks {
        let band = if c.quantity.ends_with("below 86 km") {
            "below 86 km"
        } else {
            "86–1000 km"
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
