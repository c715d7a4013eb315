//! Accuracy of [`Us76`] against the reference data of `refdata/us76` (path in `EDL_US76_DIR`),
//! with the readers, error measures and gates of edl-validation that `cargo xtask validate`
//! reports (`edl_validation::us76`, `edl_validation::gates`):
//! - `reference_table.csv`: an independent computation of the standard (0.5 km steps to 86 km,
//!   0.1 km to 200 km, 1 km to 1000 km). Asserted on every row: T within 0.01 K; P and ρ within
//!   1e-5 relative below 86 km and 0.2 % from 86 km to 1000 km.
//! - `published_levels.csv`: the standard's Table I at selected levels (≈ 5 significant
//!   figures). Asserted: T, P, ρ and a within 1e-4 relative below 86 km, 0.2 % from 86 km up;
//!   T within 0.01 K and a within 0.01 m/s absolute as well.
//!
//! Missing data: skipped locally, a failure under `CI` (`edl_validation::data_set`). The worst
//! errors per band are printed; run with `--nocapture`.

use std::path::PathBuf;

use edl_atmos::Us76;
use edl_validation::data_set::{US76_VAR, for_test};
use edl_validation::gates::{
    US76_PUBLISHED_SPEED_OF_SOUND_M_S, US76_PUBLISHED_TEMPERATURE_K, US76_TABLE_TEMPERATURE_K,
    within,
};
use edl_validation::us76::{
    Band, PUBLISHED_QUANTITIES, Worst, evaluate, published_errors, read_published_levels,
    read_reference_table, table_errors,
};

fn data_dir(test: &str) -> Option<PathBuf> {
    for_test(US76_VAR, test)
}

#[test]
fn reference_table() {
    let Some(dir) = data_dir("reference_data::reference_table") else {
        return;
    };
    let rows = read_reference_table(&dir).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        rows.len() > 2000,
        "reference table has only {} rows",
        rows.len()
    );
    let us76 = Us76::new();
    // [band][T (K), p, rho, a, M (relative)]
    let mut worst = [[Worst::default(); 5]; 2];
    let mut failures = Vec::new();
    for row in &rows {
        let z_km = row.altitude_km;
        let Some(model) = evaluate(&us76, row.altitude_m) else {
            failures.push(format!("{z_km} km: no state"));
            continue;
        };
        let band = Band::of(row.altitude_m);
        let e = table_errors(&model, &row.values);
        for (k, ek) in e.iter().enumerate() {
            worst[band.index()][k].add(*ek, row.altitude_m);
        }
        let tol = band.table_tolerance();
        if !(within(e[0], US76_TABLE_TEMPERATURE_K) && within(e[1], tol) && within(e[2], tol)) {
            failures.push(format!(
                "{z_km} km: |dT| {:.3e} K, |dp/p| {:.3e}, |drho/rho| {:.3e}",
                e[0], e[1], e[2]
            ));
        }
    }
    for band in [Band::Lower, Band::Upper] {
        let w = &worst[band.index()];
        println!(
            "reference_table.csv {:>12} ({} rows): |dT| {:.3e} K @ {:.1} km, |dp/p| {:.3e} @ {:.1} km, |drho/rho| {:.3e} @ {:.1} km, |dM/M| {:.2e}",
            band.name(),
            w[0].count,
            w[0].error,
            w[0].altitude_m / 1e3,
            w[1].error,
            w[1].altitude_m / 1e3,
            w[2].error,
            w[2].altitude_m / 1e3,
            w[4].error
        );
    }
    assert!(
        failures.is_empty(),
        "{} rows out of tolerance:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn published_levels() {
    let Some(dir) = data_dir("reference_data::published_levels") else {
        return;
    };
    let rows = read_published_levels(&dir).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        rows.len() >= 20,
        "published levels has only {} rows",
        rows.len()
    );
    let us76 = Us76::new();
    let mut worst = [[Worst::default(); 4]; 2];
    let mut failures = Vec::new();
    for row in &rows {
        let z_km = row.altitude_km;
        let model = evaluate(&us76, row.altitude_m);
        let band = Band::of(row.altitude_m);
        for (k, e) in published_errors(model.as_ref(), &row.values)
            .iter()
            .enumerate()
        {
            let Some(e) = *e else {
                continue;
            };
            worst[band.index()][k].add(e, row.altitude_m);
            if !within(e, band.published_tolerance()) {
                failures.push(format!("{z_km} km: {} {e:.3e}", PUBLISHED_QUANTITIES[k]));
            }
        }
        if let Some(m) = model {
            let (t, a) = (row.values.temperature_k, row.values.speed_of_sound_m_s);
            let dt = (m.temperature_k - t).abs();
            if !t.is_nan() && !within(dt, US76_PUBLISHED_TEMPERATURE_K) {
                failures.push(format!("{z_km} km: |dT| {dt:.3e} K"));
            }
            let da = (m.speed_of_sound_m_s - a).abs();
            if !a.is_nan() && !within(da, US76_PUBLISHED_SPEED_OF_SOUND_M_S) {
                failures.push(format!("{z_km} km: speed of sound |da| {da:.3e} m/s"));
            }
        }
    }
    for band in [Band::Lower, Band::Upper] {
        for (k, q) in PUBLISHED_QUANTITIES.iter().enumerate() {
            let w = &worst[band.index()][k];
            println!(
                "published_levels.csv {:>12}: {q} {:.3e} @ {:.1} km ({} levels)",
                band.name(),
                w.error,
                w.altitude_m / 1e3,
                w.count
            );
        }
    }
    assert!(
        failures.is_empty(),
        "{} values out of tolerance:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
