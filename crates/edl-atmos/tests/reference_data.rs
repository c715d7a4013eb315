//! Accuracy of [`Us76`] against the reference data of `refdata/us76` (path in `EDL_US76_DIR`).
//!
//! - `reference_table.csv`: an independent computation of the standard (0.5 km steps to 86 km,
//!   0.1 km to 200 km, 1 km to 1000 km). Asserted on every row: T within 0.01 K; P and ρ within
//!   1e-5 relative below 86 km and 0.2 % from 86 km to 1000 km.
//! - `published_levels.csv`: the standard's Table I at selected levels (≈ 5 significant
//!   figures). Asserted: 1e-4 relative below 86 km, 0.2 % from 86 km up; T within 0.01 K (the
//!   file's temperatures have 5-6 digits).
//!
//! The worst errors per band (0-86, 86-200, 200-1000 km) are printed; run with `--nocapture`.

use std::path::PathBuf;

use edl_atmos::{Atmosphere, Us76};

#[path = "support/data_set.rs"]
mod data_set;

/// `EDL_US76_DIR` for the test `test` (skipped locally, a failure under CI, when missing).
fn data_dir(test: &str) -> Option<PathBuf> {
    data_set::data_set("EDL_US76_DIR", test)
}

/// Rows of a CSV file with a header, skipping `#` comments: (header, rows of optional numbers).
fn read_csv(path: &PathBuf) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .map(|h| h.split(',').map(|s| s.trim().to_string()).collect())
        .unwrap_or_default();
    let rows =
        lines
            .map(|l| {
                l.split(',')
                    .map(|c| {
                        let c = c.trim();
                        if c.is_empty() {
                            None
                        } else {
                            Some(c.parse::<f64>().unwrap_or_else(|_| {
                                panic!("bad number {c:?} in {}", path.display())
                            }))
                        }
                    })
                    .collect()
            })
            .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Worst errors in one altitude band.
#[derive(Default, Clone, Copy)]
struct Worst {
    rows: usize,
    t_k: (f64, f64),
    p_rel: (f64, f64),
    rho_rel: (f64, f64),
}

impl Worst {
    fn update(slot: &mut (f64, f64), error: f64, altitude_km: f64) {
        if error.abs() > slot.0.abs() {
            *slot = (error, altitude_km);
        }
    }
}

const BANDS: [&str; 3] = ["[-5, 86) km", "[86, 200) km", "[200, 1000] km"];

fn band(altitude_km: f64) -> usize {
    if altitude_km < 86.0 {
        0
    } else if altitude_km < 200.0 {
        1
    } else {
        2
    }
}

fn report(title: &str, worst: &[Worst; 3]) {
    println!("{title}: worst errors (model - reference), relative for p and rho, at altitude");
    for (w, name) in worst.iter().zip(BANDS.iter()) {
        println!(
            "  {name:>14} ({:4} rows): T {:+.3e} K @ {:.1} km | p {:+.3e} @ {:.1} km | rho {:+.3e} @ {:.1} km",
            w.rows, w.t_k.0, w.t_k.1, w.p_rel.0, w.p_rel.1, w.rho_rel.0, w.rho_rel.1
        );
    }
}

#[test]
fn reference_table() {
    let Some(dir) = data_dir("reference_data::reference_table") else {
        return;
    };
    let (header, rows) = read_csv(&dir.join("reference_table.csv"));
    let (ia, it, ip, ir) = (
        column(&header, "altitude_m"),
        column(&header, "temperature_K"),
        column(&header, "pressure_Pa"),
        column(&header, "density_kg_m3"),
    );
    let im = column(&header, "molar_mass_kg_mol");
    let us76 = Us76::new();
    let mut worst = [Worst::default(); 3];
    let mut worst_m = [0.0_f64; 3];
    let mut failures = Vec::new();
    assert!(
        rows.len() > 2000,
        "reference table has only {} rows",
        rows.len()
    );
    for row in &rows {
        let get = |i: usize| row[i].unwrap_or_else(|| panic!("empty cell in row {row:?}"));
        let z = get(ia);
        let s = us76.state(z).unwrap_or_else(|e| panic!("{e}"));
        let z_km = z / 1e3;
        let b = band(z_km);
        let w = &mut worst[b];
        w.rows += 1;
        let dt = s.temperature_k - get(it);
        let dp = s.pressure_pa / get(ip) - 1.0;
        let dr = s.density_kg_m3 / get(ir) - 1.0;
        worst_m[b] = worst_m[b].max((s.molar_mass_kg_mol / get(im) - 1.0).abs());
        Worst::update(&mut w.t_k, dt, z_km);
        Worst::update(&mut w.p_rel, dp, z_km);
        Worst::update(&mut w.rho_rel, dr, z_km);
        let tol = if z_km < 86.0 { 1e-5 } else { 2e-3 };
        if dt.abs() > 0.01 || dp.abs() > tol || dr.abs() > tol {
            failures.push(format!(
                "{z_km} km: dT {dt:+.3e} K, dp {dp:+.3e}, drho {dr:+.3e}"
            ));
        }
    }
    report("reference_table.csv", &worst);
    println!(
        "  molar mass, worst relative: {:.2e} / {:.2e} / {:.2e}",
        worst_m[0], worst_m[1], worst_m[2]
    );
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
    let (header, rows) = read_csv(&dir.join("published_levels.csv"));
    let (ia, it, ip, ir) = (
        column(&header, "altitude_km"),
        column(&header, "temperature_K"),
        column(&header, "pressure_Pa"),
        column(&header, "density_kg_m3"),
    );
    let ia_sound = column(&header, "speed_of_sound_m_s");
    // The reference table at the same levels, to show where the two files disagree.
    let (ref_header, ref_rows) = read_csv(&dir.join("reference_table.csv"));
    let (ra, rp, rr) = (
        column(&ref_header, "altitude_m"),
        column(&ref_header, "pressure_Pa"),
        column(&ref_header, "density_kg_m3"),
    );
    let reference_at = |z_m: f64| {
        ref_rows
            .iter()
            .find(|r| r[ra].is_some_and(|a| (a - z_m).abs() < 1e-6))
            .map(|r| (r[rp].unwrap_or(f64::NAN), r[rr].unwrap_or(f64::NAN)))
    };
    let mut reference_vs_published = [(0.0_f64, 0.0_f64); 3];
    let us76 = Us76::new();
    let mut worst = [Worst::default(); 3];
    let mut failures = Vec::new();
    assert!(
        rows.len() >= 20,
        "published levels has only {} rows",
        rows.len()
    );
    for row in &rows {
        let z_km = row[ia].unwrap_or(f64::NAN);
        let s = us76.state(z_km * 1e3).unwrap_or_else(|e| panic!("{e}"));
        let b = band(z_km);
        let w = &mut worst[b];
        w.rows += 1;
        let tol = if z_km < 86.0 { 1e-4 } else { 2e-3 };
        if let Some((p_ref, rho_ref)) = reference_at(z_km * 1e3) {
            let slot = &mut reference_vs_published[b];
            if let Some(p) = row[ip] {
                slot.0 = slot.0.max((p_ref / p - 1.0).abs());
            }
            if let Some(r) = row[ir] {
                slot.1 = slot.1.max((rho_ref / r - 1.0).abs());
            }
        }
        if let Some(t) = row[it] {
            let dt = s.temperature_k - t;
            Worst::update(&mut w.t_k, dt, z_km);
            if dt.abs() > 0.01 {
                failures.push(format!("{z_km} km: dT {dt:+.3e} K"));
            }
        }
        if let Some(p) = row[ip] {
            let dp = s.pressure_pa / p - 1.0;
            Worst::update(&mut w.p_rel, dp, z_km);
            if dp.abs() > tol {
                failures.push(format!("{z_km} km: dp {dp:+.3e}"));
            }
        }
        if let Some(r) = row[ir] {
            let dr = s.density_kg_m3 / r - 1.0;
            Worst::update(&mut w.rho_rel, dr, z_km);
            if dr.abs() > tol {
                failures.push(format!("{z_km} km: drho {dr:+.3e}"));
            }
        }
        if let Some(a) = row.get(ia_sound).copied().flatten() {
            // Table I gives the speed of sound to 5 digits (0.01 m/s).
            let da = s.speed_of_sound_m_s - a;
            if da.abs() > 0.01 {
                failures.push(format!("{z_km} km: speed of sound {da:+.3e} m/s"));
            }
        }
    }
    report("published_levels.csv", &worst);
    for (name, (p, r)) in BANDS.iter().zip(reference_vs_published.iter()) {
        println!(
            "  for comparison, reference_table.csv vs published_levels.csv {name:>14}: |p| {p:.3e}, |rho| {r:.3e}"
        );
    }
    assert!(
        failures.is_empty(),
        "{} values out of tolerance:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The data-set lookup tells unset, empty and non-directory apart (cargo sets
/// `CARGO_MANIFEST_DIR` and `CARGO_PKG_NAME` for the test process).
#[test]
fn data_set_lookup() {
    let unset = data_set::locate("EDL_TEST_VARIABLE_THAT_IS_NEVER_SET");
    assert_eq!(
        unset,
        Err("EDL_TEST_VARIABLE_THAT_IS_NEVER_SET is not set".to_string())
    );
    assert!(data_set::locate("CARGO_MANIFEST_DIR").is_ok_and(|d| d.join("Cargo.toml").is_file()));
    let not_dir = data_set::locate("CARGO_PKG_NAME");
    assert!(
        not_dir
            .as_ref()
            .is_err_and(|e| e.ends_with("is not a directory")),
        "{not_dir:?}"
    );
}
