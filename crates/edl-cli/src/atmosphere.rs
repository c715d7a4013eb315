//! `edl atmosphere`: prints the US Standard Atmosphere 1976 as CSV.
//!
//! One row per altitude `from + i·step` (computed without accumulation) up to `to`, inclusive
//! when it falls on the grid (within 1e-9 of a step). Columns: geometric altitude \[m\],
//! temperature \[K\], pressure \[Pa\], density \[kg/m³\], speed of sound \[m/s\], dynamic viscosity
//! [Pa·s] (empty above 86 km, where the standard does not define it), mean molar mass
//! [kg/mol]. Bad arguments give a one-line error on stderr and exit code 2.

use std::io::{BufWriter, ErrorKind, Write};
use std::process::ExitCode;

use edl_atmos::{Atmosphere, AtmosphereState, Us76};

/// Most rows one call may print (a guard against a step typed in the wrong unit).
const MAX_ROWS: f64 = 10_000_000.0;

/// The CSV header (the first seven columns are a stable interface).
pub const HEADER: &str = "altitude_m,temperature_K,pressure_Pa,density_kg_m3,speed_of_sound_m_s,dynamic_viscosity_Pa_s,molar_mass_kg_mol";

/// Arguments of `edl atmosphere`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Output: CSV on stdout with the columns altitude_m, temperature_K, pressure_Pa, \
density_kg_m3, speed_of_sound_m_s, dynamic_viscosity_Pa_s, molar_mass_kg_mol (geometric altitude; SI units). \
The viscosity cell is empty above 86 km, where the standard does not define it; the speed of sound there is \
sqrt(1.4 p / rho), a continuation outside the standard.\n\n\
Example: edl atmosphere --from-km 0 --to-km 120 --step-km 1 > us76.csv"
)]
pub struct AtmosphereArgs {
    /// Lowest geometric altitude (km), at least -5.
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        value_name = "KM"
    )]
    pub from_km: f64,
    /// Highest geometric altitude (km), at most 1000.
    #[arg(
        long,
        default_value_t = 86.0,
        allow_negative_numbers = true,
        value_name = "KM"
    )]
    pub to_km: f64,
    /// Altitude step (km), positive.
    #[arg(
        long,
        default_value_t = 1.0,
        allow_negative_numbers = true,
        value_name = "KM"
    )]
    pub step_km: f64,
}

/// The altitudes \[m\] to print, or the reason the arguments are impossible.
fn altitudes_m(args: &AtmosphereArgs) -> Result<Vec<f64>, String> {
    let (from, to, step) = (args.from_km, args.to_km, args.step_km);
    for (name, value) in [("--from-km", from), ("--to-km", to), ("--step-km", step)] {
        if !value.is_finite() {
            return Err(format!("{name} must be a finite number, got {value}"));
        }
    }
    let (min_km, max_km) = (Us76::MIN_ALTITUDE_M / 1e3, Us76::MAX_ALTITUDE_M / 1e3);
    if step <= 0.0 {
        return Err(format!("--step-km must be positive, got {step}"));
    }
    if from > to {
        return Err(format!("--from-km ({from}) must not exceed --to-km ({to})"));
    }
    if from < min_km || to > max_km {
        return Err(format!(
            "the altitude range {from} km to {to} km leaves the standard's {min_km} km to {max_km} km"
        ));
    }
    let intervals = ((to - from) / step * (1.0 + 1e-12) + 1e-9).floor();
    if intervals + 1.0 > MAX_ROWS {
        return Err(format!(
            "{} rows requested (more than {MAX_ROWS}): use a larger --step-km",
            intervals + 1.0
        ));
    }
    // `intervals` is a non-negative integer-valued float below MAX_ROWS.
    Ok((0..=intervals as u64)
        .map(|i| ((from + i as f64 * step) * 1e3).min(to * 1e3))
        .collect())
}

fn row(altitude_m: f64, s: &AtmosphereState) -> String {
    let viscosity = s
        .dynamic_viscosity_pa_s
        .map_or_else(String::new, |mu| format!("{mu:.8e}"));
    format!(
        "{altitude_m},{:.6},{:.8e},{:.8e},{:.6},{viscosity},{:.8e}",
        s.temperature_k, s.pressure_pa, s.density_kg_m3, s.speed_of_sound_m_s, s.molar_mass_kg_mol
    )
}

/// Runs `edl atmosphere`.
pub fn run(args: &AtmosphereArgs) -> ExitCode {
    let altitudes = match altitudes_m(args) {
        Ok(a) => a,
        Err(message) => {
            crate::cases::warn(&format!("error: {message}"));
            return ExitCode::from(2);
        }
    };
    let us76 = Us76::new();
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut write = || -> std::io::Result<Result<(), String>> {
        writeln!(out, "{HEADER}")?;
        for &z in &altitudes {
            match us76.state(z) {
                Ok(s) => writeln!(out, "{}", row(z, &s))?,
                Err(e) => return Ok(Err(e.to_string())),
            }
        }
        out.flush()?;
        Ok(Ok(()))
    };
    match write() {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(message)) => {
            crate::cases::warn(&format!("error: {message}"));
            ExitCode::from(1)
        }
        // A closed pipe (`edl atmosphere | head`) is not an error of ours.
        Err(e) if e.kind() == ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            crate::cases::warn(&format!("error: cannot write to stdout: {e}"));
            ExitCode::from(1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(from_km: f64, to_km: f64, step_km: f64) -> AtmosphereArgs {
        AtmosphereArgs {
            from_km,
            to_km,
            step_km,
        }
    }

    #[test]
    fn grid_includes_both_ends() {
        let a = altitudes_m(&args(0.0, 120.0, 1.0)).unwrap_or_default();
        assert_eq!(a.len(), 121);
        assert_eq!(a[0], 0.0);
        assert_eq!(a[120], 120_000.0);
        let a = altitudes_m(&args(0.0, 1.0, 0.1)).unwrap_or_default();
        assert_eq!(a.len(), 11);
        assert_eq!(a[10], 1_000.0);
        let a = altitudes_m(&args(-5.0, 1000.0, 0.5)).unwrap_or_default();
        assert_eq!(a.len(), 2011);
        assert_eq!(
            altitudes_m(&args(5.0, 5.0, 1.0)).unwrap_or_default(),
            vec![5_000.0]
        );
    }

    #[test]
    fn bad_arguments_are_rejected() {
        for (f, t, s) in [
            (0.0, 10.0, 0.0),
            (0.0, 10.0, -1.0),
            (10.0, 0.0, 1.0),
            (0.0, 1001.0, 1.0),
            (-6.0, 10.0, 1.0),
            (f64::NAN, 10.0, 1.0),
            (0.0, 1000.0, 1e-6),
        ] {
            assert!(altitudes_m(&args(f, t, s)).is_err(), "{f} {t} {s}");
        }
    }

    #[test]
    fn rows_have_seven_columns_and_empty_viscosity_above_86_km() {
        let us76 = Us76::new();
        let low = row(0.0, &us76.state(0.0).unwrap_or_else(|e| panic!("{e}")));
        assert_eq!(low.split(',').count(), 7);
        assert!(low.starts_with("0,288.150000,1.01325000e5,"), "{low}");
        let high = row(
            120_000.0,
            &us76.state(120_000.0).unwrap_or_else(|e| panic!("{e}")),
        );
        let cells: Vec<&str> = high.split(',').collect();
        assert_eq!(cells.len(), 7);
        assert_eq!(cells[5], "");
        assert_eq!(HEADER.split(',').count(), 7);
    }
}
