//! US Standard Atmosphere 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335): the reference files, the
//! altitude bands and the error measures.
//!
//! The data set (folder [`crate::data_set::US76_VAR`]) holds
//! - [`REFERENCE_TABLE`]: an independent computation of the standard's equations (closed-form
//!   layers to 86 km, species number-density integration above), 0.5 km steps to 86 km, 0.1 km
//!   to 200 km, 1 km to 1000 km, geometric altitude in metres;
//! - [`PUBLISHED_LEVELS`]: the standard's Table I at selected levels as transcribed, altitude
//!   in km; an empty cell is a quantity not given at that level (NaN here, never compared).
//!
//! Errors: temperature against the table as |ΔT| in kelvin; every other quantity as the
//! relative error |a − b|/|b|. The two bands are below 86 km and from 86 km (included) to
//! 1000 km; their gates are in [`crate::gates`]. [`Worst`] keeps the largest error of a band
//! and where it occurs, a NaN counting as infinitely bad.

use std::path::Path;

use edl_atmos::{Atmosphere, AtmosphereState};

use crate::gates::{US76_PUBLISHED_LOWER_REL, US76_TABLE_LOWER_REL, US76_UPPER_REL};
use crate::{NumericCsv, ValidationError, read_numeric_csv};

/// The reference table's file name.
pub const REFERENCE_TABLE: &str = "reference_table.csv";

/// The published levels' file name.
pub const PUBLISHED_LEVELS: &str = "published_levels.csv";

/// The top of the lower band (exclusive) \[m\].
pub const LOWER_TOP_M: f64 = 86_000.0;

/// The two altitude bands of the gates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Band {
    /// Below 86 km.
    Lower,
    /// From 86 km (included) to 1000 km.
    Upper,
}

impl Band {
    /// The band of a geometric altitude \[m\].
    pub fn of(altitude_m: f64) -> Band {
        if altitude_m >= LOWER_TOP_M {
            Band::Upper
        } else {
            Band::Lower
        }
    }

    /// 0 for the lower band, 1 for the upper (an index into per-band arrays).
    pub fn index(self) -> usize {
        match self {
            Band::Lower => 0,
            Band::Upper => 1,
        }
    }

    /// The band's name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Band::Lower => "below 86 km",
            Band::Upper => "86–1000 km",
        }
    }

    /// The relative gate of pressure and density against the reference table.
    pub fn table_tolerance(self) -> f64 {
        match self {
            Band::Lower => US76_TABLE_LOWER_REL,
            Band::Upper => US76_UPPER_REL,
        }
    }

    /// The relative gate of every quantity against the published levels.
    pub fn published_tolerance(self) -> f64 {
        match self {
            Band::Lower => US76_PUBLISHED_LOWER_REL,
            Band::Upper => US76_UPPER_REL,
        }
    }
}

/// The quantities of one altitude, SI (a model's or a reference's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Values {
    /// Temperature \[K\].
    pub temperature_k: f64,
    /// Pressure \[Pa\].
    pub pressure_pa: f64,
    /// Density \[kg/m³\].
    pub density_kg_m3: f64,
    /// Speed of sound \[m/s\].
    pub speed_of_sound_m_s: f64,
    /// Mean molar mass \[kg/mol\] (NaN in the published levels, which do not give it).
    pub molar_mass_kg_mol: f64,
}

impl From<&AtmosphereState> for Values {
    fn from(s: &AtmosphereState) -> Values {
        Values {
            temperature_k: s.temperature_k,
            pressure_pa: s.pressure_pa,
            density_kg_m3: s.density_kg_m3,
            speed_of_sound_m_s: s.speed_of_sound_m_s,
            molar_mass_kg_mol: s.molar_mass_kg_mol,
        }
    }
}

/// The model's values at a geometric altitude \[m\]; `None` where the model fails there.
pub fn evaluate(model: &impl Atmosphere, altitude_m: f64) -> Option<Values> {
    model.state(altitude_m).ok().map(|s| Values::from(&s))
}

/// One row of a reference file: geometric altitude \[m\] and the reference values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Geometric altitude \[m\].
    pub altitude_m: f64,
    /// The same altitude \[km\] (the file's number for the published levels, which are in km).
    pub altitude_km: f64,
    /// The reference values (NaN where not given).
    pub values: Values,
}

/// The relative error |a − b| / |b|.
pub fn relative_error(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Errors of a model against a reference-table row: [|ΔT| in K, |Δp/p|, |Δρ/ρ|, |Δa/a|,
/// |ΔM/M|].
pub fn table_errors(model: &Values, reference: &Values) -> [f64; 5] {
    [
        (model.temperature_k - reference.temperature_k).abs(),
        relative_error(model.pressure_pa, reference.pressure_pa),
        relative_error(model.density_kg_m3, reference.density_kg_m3),
        relative_error(model.speed_of_sound_m_s, reference.speed_of_sound_m_s),
        relative_error(model.molar_mass_kg_mol, reference.molar_mass_kg_mol),
    ]
}

/// The quantities of the published levels, in the order of [`published_errors`].
pub const PUBLISHED_QUANTITIES: [&str; 4] = [
    "temperature |ΔT/T|",
    "pressure |Δp/p|",
    "density |Δρ/ρ|",
    "speed of sound |Δa/a|",
];

/// Relative errors of a model against a published level: T, p, ρ, a; `None` where the level
/// does not give the quantity. A model that failed at this altitude (`None`) is infinitely
/// wrong wherever the level gives a value.
pub fn published_errors(model: Option<&Values>, reference: &Values) -> [Option<f64>; 4] {
    let pick = |v: &Values| {
        [
            v.temperature_k,
            v.pressure_pa,
            v.density_kg_m3,
            v.speed_of_sound_m_s,
        ]
    };
    let mine = model.map(pick);
    let mut out = [None; 4];
    for (k, r) in pick(reference).into_iter().enumerate() {
        if !r.is_nan() {
            out[k] = Some(mine.map_or(f64::INFINITY, |m| relative_error(m[k], r)));
        }
    }
    out
}

/// The largest error seen in a band, where it occurs, and how many rows were compared.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Worst {
    /// The largest error (infinite when a comparison gave NaN or the model failed).
    pub error: f64,
    /// Where it occurs \[m\].
    pub altitude_m: f64,
    /// Rows compared.
    pub count: usize,
}

impl Worst {
    /// Adds one error at `altitude_m` (a NaN error counts as infinitely bad).
    pub fn add(&mut self, error: f64, altitude_m: f64) {
        self.count += 1;
        let e = if error.is_nan() { f64::INFINITY } else { error };
        if e > self.error || self.count == 1 {
            self.error = e;
            self.altitude_m = altitude_m;
        }
    }
}

/// Reads [`REFERENCE_TABLE`] of the data set `dir`.
pub fn read_reference_table(dir: &Path) -> Result<Vec<Row>, ValidationError> {
    let csv = read_numeric_csv(&dir.join(REFERENCE_TABLE))?;
    rows(&csv, "altitude_m", false, Some("molar_mass_kg_mol"))
}

/// Reads [`PUBLISHED_LEVELS`] of the data set `dir` (altitudes converted from km to m).
pub fn read_published_levels(dir: &Path) -> Result<Vec<Row>, ValidationError> {
    let csv = read_numeric_csv(&dir.join(PUBLISHED_LEVELS))?;
    rows(&csv, "altitude_km", true, None)
}

fn rows(
    csv: &NumericCsv,
    altitude: &str,
    in_km: bool,
    molar_mass: Option<&str>,
) -> Result<Vec<Row>, ValidationError> {
    let z = csv.column(altitude)?;
    let t = csv.column("temperature_K")?;
    let p = csv.column("pressure_Pa")?;
    let rho = csv.column("density_kg_m3")?;
    let a = csv.column("speed_of_sound_m_s")?;
    let m = match molar_mass {
        Some(name) => Some(csv.column(name)?),
        None => None,
    };
    Ok((0..csv.len())
        .map(|i| Row {
            altitude_m: if in_km { z[i] * 1000.0 } else { z[i] },
            altitude_km: if in_km { z[i] } else { z[i] / 1000.0 },
            values: Values {
                temperature_k: t[i],
                pressure_pa: p[i],
                density_kg_m3: rho[i],
                speed_of_sound_m_s: a[i],
                molar_mass_kg_mol: m.map_or(f64::NAN, |m| m[i]),
            },
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_include_86_km_in_the_upper_one() {
        assert_eq!(Band::of(85_999.0), Band::Lower);
        assert_eq!(Band::of(86_000.0), Band::Upper);
        assert_eq!(Band::Lower.table_tolerance(), 1e-5);
        assert_eq!(Band::Upper.published_tolerance(), 2e-3);
    }

    #[test]
    fn worst_keeps_the_largest_and_counts_nan_as_infinite() {
        let mut w = Worst::default();
        w.add(0.0, 1.0);
        assert_eq!((w.error, w.altitude_m, w.count), (0.0, 1.0, 1));
        w.add(3.0, 2.0);
        w.add(1.0, 3.0);
        assert_eq!((w.error, w.altitude_m, w.count), (3.0, 2.0, 3));
        w.add(f64::NAN, 4.0);
        assert_eq!((w.error, w.altitude_m), (f64::INFINITY, 4.0));
    }

    #[test]
    fn errors_are_absolute_kelvin_and_relative_otherwise() {
        let r = Values {
            temperature_k: 200.0,
            pressure_pa: 100.0,
            density_kg_m3: 2.0,
            speed_of_sound_m_s: 300.0,
            molar_mass_kg_mol: f64::NAN,
        };
        let m = Values {
            temperature_k: 200.5,
            pressure_pa: 101.0,
            density_kg_m3: 1.9,
            ..r
        };
        let e = table_errors(&m, &r);
        assert_eq!(e[0], 0.5);
        assert!((e[1] - 0.01).abs() < 1e-15 && (e[2] - 0.05).abs() < 1e-15);
        assert_eq!(e[3], 0.0);
        let partial = Values {
            pressure_pa: f64::NAN,
            ..r
        };
        let p = published_errors(Some(&m), &partial);
        assert_eq!(p[0], Some(0.0025));
        assert_eq!(p[1], None);
        assert_eq!(published_errors(None, &partial)[2], Some(f64::INFINITY));
    }
}
