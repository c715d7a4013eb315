//! A tabulated atmosphere from a sounding: altitude, temperature, and pressure and/or density.
//!
//! # File format
//!
//! CSV, comma-separated, one header line naming the columns, then one row per level. Lines
//! that are empty or start with `#` are skipped. Recognised columns (names are matched
//! without regard to case; others, such as `speed_of_sound_m_s`, are ignored, so the output of
//! `edl atmosphere` is itself a valid sounding):
//!
//! | column | unit | required |
//! |---|---|---|
//! | `altitude_m` or `altitude_km` | m or km, geometric | yes, strictly increasing |
//! | `temperature_K` | K | yes, > 0 |
//! | `pressure_Pa` | Pa | this or density (or both), > 0 |
//! | `density_kg_m3` | kg/m³ | this or pressure (or both), > 0 |
//! | `molar_mass_kg_mol` | kg/mol | no (default M0 = 0.0289644); ignored when both P and ρ are given |
//!
//! ```text
//! # Radiosonde, Esrange, 2018-09-17 12Z
//! altitude_m,temperature_K,pressure_Pa
//! 330,281.2,97500
//! 1500,273.9,84700
//! ```
//!
//! # Model
//!
//! At each level M = ρ·R*·T/P when both P and ρ are given, else the given or default molar
//! mass completes the ideal-gas law ρ = P·M/(R*·T). Between levels T and M are linear in
//! altitude and the pressure is the hydrostatic solution of a layer of linear temperature,
//! P = P_j·(T/T_j)^k with k = ln(P_j+1/P_j) / ln(T_j+1/T_j) fixed by the two levels (ln P linear
//! in altitude where T_j+1 = T_j: the isothermal layer); ρ then follows from the ideal-gas law,
//! so the state is always self-consistent. On US76 levels 1 km apart this reproduces the
//! standard between the levels to about 5e-6. The speed of sound is
//! (γ·R*·T/M)^½ and the viscosity Sutherland's law of US76 (meant for air below ~86 km).
//! Outside the table: an error or the end values, as the [`OutOfRange`] policy says. The
//! segment search and the linear formula are [`edl_core::interpolation`]'s; at a level the
//! level's values are returned exactly.

use std::path::Path;

use edl_core::interpolation::{Extrapolation, segment};

use crate::us76::constants::{GAMMA, GAS_CONSTANT, M0};
use crate::us76::sutherland_viscosity;
use crate::{AtmosError, Atmosphere, AtmosphereState, OutOfRange};

/// A sounding: levels of altitude, temperature, pressure and molar mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated {
    altitude_m: Vec<f64>,
    temperature_k: Vec<f64>,
    ln_pressure: Vec<f64>,
    /// Molar mass [kg/kmol] (the unit of R*).
    molar_mass: Vec<f64>,
    policy: OutOfRange,
    source: String,
}

#[derive(Default)]
struct Columns {
    altitude: Option<(usize, f64)>,
    temperature: Option<usize>,
    pressure: Option<usize>,
    density: Option<usize>,
    molar_mass: Option<usize>,
}

fn sounding_error(path: &str, line: usize, reason: impl Into<String>) -> AtmosError {
    AtmosError::InvalidSounding {
        path: path.to_string(),
        line,
        reason: reason.into(),
    }
}

impl Tabulated {
    /// Reads a sounding file (format in the [module docs](self)).
    pub fn from_csv_path(path: impl AsRef<Path>) -> Result<Self, AtmosError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| AtmosError::Io {
            path: name.clone(),
            source,
        })?;
        Self::from_csv_str(&text, &name)
    }

    /// Parses a sounding from text; `file_name` is used in error messages.
    pub fn from_csv_str(text: &str, file_name: &str) -> Result<Self, AtmosError> {
        let mut columns: Option<Columns> = None;
        let mut altitude = Vec::new();
        let mut temperature = Vec::new();
        let mut pressure: Vec<Option<f64>> = Vec::new();
        let mut density: Vec<Option<f64>> = Vec::new();
        let mut molar_mass: Vec<Option<f64>> = Vec::new();
        let mut lines = Vec::new();
        for (index, raw) in text.lines().enumerate() {
            let line_number = index + 1;
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let Some(cols) = &columns else {
                columns = Some(parse_header(&cells, file_name, line_number)?);
                continue;
            };
            let cell = |i: usize, name: &str| -> Result<f64, AtmosError> {
                let text = cells.get(i).copied().unwrap_or("");
                if text.is_empty() {
                    return Err(sounding_error(
                        file_name,
                        line_number,
                        format!("{name} is missing"),
                    ));
                }
                let value: f64 = text.parse().map_err(|_| {
                    sounding_error(
                        file_name,
                        line_number,
                        format!("{name} = {text:?} is not a number"),
                    )
                })?;
                if !value.is_finite() {
                    return Err(sounding_error(
                        file_name,
                        line_number,
                        format!("{name} = {value} is not finite"),
                    ));
                }
                Ok(value)
            };
            let positive = |i: usize, name: &str| -> Result<f64, AtmosError> {
                let value = cell(i, name)?;
                if value <= 0.0 {
                    return Err(sounding_error(
                        file_name,
                        line_number,
                        format!("{name} = {value} must be positive"),
                    ));
                }
                Ok(value)
            };
            let (alt_index, scale) = cols.altitude.unwrap_or((0, 1.0));
            altitude.push(cell(alt_index, "altitude")? * scale);
            temperature.push(positive(cols.temperature.unwrap_or(0), "temperature_K")?);
            pressure.push(
                cols.pressure
                    .map(|i| positive(i, "pressure_Pa"))
                    .transpose()?,
            );
            density.push(
                cols.density
                    .map(|i| positive(i, "density_kg_m3"))
                    .transpose()?,
            );
            molar_mass.push(
                cols.molar_mass
                    .map(|i| positive(i, "molar_mass_kg_mol"))
                    .transpose()?,
            );
            lines.push(line_number);
        }
        if columns.is_none() {
            return Err(sounding_error(
                file_name,
                0,
                "no header line (e.g. altitude_m,temperature_K,pressure_Pa)",
            ));
        }
        if altitude.len() < 2 {
            return Err(sounding_error(
                file_name,
                0,
                format!("needs at least 2 levels, found {}", altitude.len()),
            ));
        }
        for i in 1..altitude.len() {
            if altitude[i] <= altitude[i - 1] {
                return Err(sounding_error(
                    file_name,
                    lines[i],
                    format!(
                        "altitude {} m is not above the previous level's {} m (altitudes must increase strictly)",
                        altitude[i],
                        altitude[i - 1]
                    ),
                ));
            }
        }
        let mut ln_pressure = Vec::with_capacity(altitude.len());
        let mut molar = Vec::with_capacity(altitude.len());
        for i in 0..altitude.len() {
            let t = temperature[i];
            let (p, m) = match (pressure[i], density[i]) {
                (Some(p), Some(rho)) => (p, rho * GAS_CONSTANT * t / p),
                (Some(p), None) => (p, molar_mass[i].map_or(M0, |m| m * 1e3)),
                (None, Some(rho)) => {
                    let m = molar_mass[i].map_or(M0, |m| m * 1e3);
                    (rho * GAS_CONSTANT * t / m, m)
                }
                (None, None) => {
                    return Err(sounding_error(
                        file_name,
                        lines[i],
                        "neither pressure nor density given",
                    ));
                }
            };
            if !(p.is_finite() && p > 0.0 && m.is_finite() && m > 0.0) {
                return Err(sounding_error(
                    file_name,
                    lines[i],
                    "pressure, density and temperature give no finite positive state",
                ));
            }
            ln_pressure.push(p.ln());
            molar.push(m);
        }
        Ok(Tabulated {
            altitude_m: altitude,
            temperature_k: temperature,
            ln_pressure,
            molar_mass: molar,
            policy: OutOfRange::Error,
            source: file_name.to_string(),
        })
    }

    /// A dry-air table (molar mass M0) from the thermodynamic levels of a sounding (at least
    /// two, strictly increasing in altitude, T and p positive: the sounding parsers guarantee
    /// it; a violation is an error naming the level's line).
    pub fn from_levels(
        levels: &[crate::sounding::ThermoLevel],
        source: &str,
    ) -> Result<Self, AtmosError> {
        if levels.len() < 2 {
            return Err(sounding_error(
                source,
                0,
                format!("needs at least 2 levels, found {}", levels.len()),
            ));
        }
        for (i, l) in levels.iter().enumerate() {
            let increasing = i == 0 || l.altitude_m > levels[i - 1].altitude_m;
            if !(increasing && l.temperature_k > 0.0 && l.pressure_pa > 0.0) {
                return Err(sounding_error(
                    source,
                    l.line,
                    "a level not above the previous one or without positive temperature and pressure",
                ));
            }
        }
        Ok(Tabulated {
            altitude_m: levels.iter().map(|l| l.altitude_m).collect(),
            temperature_k: levels.iter().map(|l| l.temperature_k).collect(),
            ln_pressure: levels.iter().map(|l| l.pressure_pa.ln()).collect(),
            molar_mass: vec![M0; levels.len()],
            policy: OutOfRange::Error,
            source: source.to_string(),
        })
    }

    /// The same table with another out-of-range policy.
    pub fn with_policy(mut self, policy: OutOfRange) -> Self {
        self.policy = policy;
        self
    }

    /// Lowest and highest altitude of the table \[m\].
    pub fn altitude_range_m(&self) -> (f64, f64) {
        (
            self.altitude_m.first().copied().unwrap_or(0.0),
            self.altitude_m.last().copied().unwrap_or(0.0),
        )
    }

    /// Number of levels.
    pub fn len(&self) -> usize {
        self.altitude_m.len()
    }

    /// Whether the table has no levels (never true for a table built by this crate).
    pub fn is_empty(&self) -> bool {
        self.altitude_m.is_empty()
    }

    /// The file (or name) the table was read from.
    pub fn source(&self) -> &str {
        &self.source
    }
}

fn parse_header(cells: &[&str], file_name: &str, line: usize) -> Result<Columns, AtmosError> {
    let mut c = Columns::default();
    for (i, name) in cells.iter().enumerate() {
        match name.to_ascii_lowercase().as_str() {
            "altitude_m" => c.altitude = Some((i, 1.0)),
            "altitude_km" => c.altitude = Some((i, 1e3)),
            "temperature_k" => c.temperature = Some(i),
            "pressure_pa" => c.pressure = Some(i),
            "density_kg_m3" => c.density = Some(i),
            "molar_mass_kg_mol" => c.molar_mass = Some(i),
            _ => {}
        }
    }
    if c.altitude.is_none() {
        return Err(sounding_error(
            file_name,
            line,
            "header has no altitude_m or altitude_km column",
        ));
    }
    if c.temperature.is_none() {
        return Err(sounding_error(
            file_name,
            line,
            "header has no temperature_K column",
        ));
    }
    if c.pressure.is_none() && c.density.is_none() {
        return Err(sounding_error(
            file_name,
            line,
            "header needs a pressure_Pa or a density_kg_m3 column",
        ));
    }
    Ok(c)
}

impl Atmosphere for Tabulated {
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        if !altitude_m.is_finite() {
            return Err(AtmosError::NotFinite {
                quantity: "altitude_m",
                value: altitude_m,
            });
        }
        // The policy is applied below: `Clamp` finds the end levels for an outside altitude.
        let Some(seg) = segment(&self.altitude_m, altitude_m, Extrapolation::Clamp) else {
            return Err(sounding_error(&self.source, 0, "the table is empty"));
        };
        let (min_m, max_m) = self.altitude_range_m();
        if (altitude_m < min_m || altitude_m > max_m) && self.policy == OutOfRange::Error {
            return Err(AtmosError::OutsideTable {
                altitude_m,
                min_m,
                max_m,
            });
        }
        let j = seg.index;
        let t = seg.value(&self.temperature_k);
        let ln_p = if seg.t == 0.0 {
            self.ln_pressure[j]
        } else {
            let (t0, t1) = (self.temperature_k[j], self.temperature_k[j + 1]);
            if (t1 / t0 - 1.0).abs() > 1e-9 {
                // P = P_j·(T/T_j)^k, k = ln(P_j+1/P_j) / ln(T_j+1/T_j): the hydrostatic
                // solution of a layer with linear temperature, through both levels.
                let k = (self.ln_pressure[j + 1] - self.ln_pressure[j]) / (t1 / t0).ln();
                self.ln_pressure[j] + k * (t / t0).ln()
            } else {
                seg.value(&self.ln_pressure)
            }
        };
        let m = seg.value(&self.molar_mass);
        let p = ln_p.exp();
        let rt_over_m = GAS_CONSTANT * t / m;
        Ok(AtmosphereState {
            temperature_k: t,
            pressure_pa: p,
            density_kg_m3: p / rt_over_m,
            speed_of_sound_m_s: (GAMMA * rt_over_m).sqrt(),
            dynamic_viscosity_pa_s: Some(sutherland_viscosity(t)),
            molar_mass_kg_mol: m * 1e-3,
        })
    }
}
