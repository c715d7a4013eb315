//! The CSV sounding format.
//!
//! Comma-separated; lines that are empty or start with `#` are comments; the first other line
//! is the header naming the columns (names matched without regard to case, surrounding blanks
//! ignored, unknown columns ignored), then one row per level:
//!
//! | column | unit | meaning | allowed range |
//! |---|---|---|---|
//! | `altitude_m` | m | geometric altitude, strictly increasing; required | [−20 000, 1e7] |
//! | `speed_m_s`, `from_deg` | m/s, deg | wind speed and the direction it blows FROM, clockwise from north | [0, 1000], [0, 360) |
//! | `north_m_s`, `east_m_s` | m/s | wind components, the direction the air moves TO | [−1000, 1000] each |
//! | `temperature_k` | K | temperature | (0, 2000] |
//! | `pressure_pa` | Pa | pressure | (0, 2e5] |
//!
//! The wind is given by one of the two pairs (not both); temperature and pressure are
//! optional (needed only for [`crate::AtmosphereModel::Sounding`]). A header with neither a wind
//! pair nor temperature and pressure is an error.
//!
//! ```text
//! # Constructed sounding, westerly jet
//! altitude_m,speed_m_s,from_deg,temperature_k,pressure_pa
//! 0,4,300,288.15,101325
//! 10000,35,270,223.25,26436
//! ```
//!
//! **Missing values**: an empty cell is missing. A row whose wind pair is incomplete is
//! skipped for the wind; one without temperature or pressure for the thermodynamics; a row
//! without `altitude_m` is an error (unlike a UWyo listing, a CSV is written for this program).
//! A non-numeric cell, a value outside its range or an altitude not above the previous row's
//! is an error with the line number.

use crate::AtmosError;

use super::{Sounding, StationInfo, ThermoLevel, WindLevel, components_from, sounding_error};

#[derive(Default)]
struct Columns {
    altitude: Option<usize>,
    speed: Option<usize>,
    from: Option<usize>,
    north: Option<usize>,
    east: Option<usize>,
    temperature: Option<usize>,
    pressure: Option<usize>,
}

/// (lower end, lower end included, upper end, upper end included, unit).
type Range = (f64, bool, f64, bool, &'static str);

const ALTITUDE: Range = (-2e4, true, 1e7, true, "m");
const SPEED: Range = (0.0, true, 1e3, true, "m/s");
const FROM: Range = (0.0, true, 360.0, false, "deg");
const COMPONENT: Range = (-1e3, true, 1e3, true, "m/s");
const TEMPERATURE: Range = (0.0, false, 2000.0, true, "K");
const PRESSURE: Range = (0.0, false, 2e5, true, "Pa");

/// Parses a CSV sounding (format in the [module docs](self)); `name` is used in error messages.
pub fn parse(text: &str, name: &str) -> Result<Sounding, AtmosError> {
    let mut columns: Option<Columns> = None;
    let mut wind = Vec::new();
    let mut thermo = Vec::new();
    let mut last: Option<(f64, usize)> = None;
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some(cols) = &columns else {
            columns = Some(header(&cells, name, line_no)?);
            continue;
        };
        let cell =
            |i: Option<usize>, column: &str, range: Range| -> Result<Option<f64>, AtmosError> {
                let Some(i) = i else { return Ok(None) };
                let text = cells.get(i).copied().unwrap_or("");
                if text.is_empty() {
                    return Ok(None);
                }
                let v: f64 = text.parse().map_err(|_| {
                    sounding_error(
                        name,
                        line_no,
                        format!("{column} = {text:?} is not a number"),
                    )
                })?;
                let (lo, lo_in, hi, hi_in, unit) = range;
                let ok = v.is_finite()
                    && (if lo_in { v >= lo } else { v > lo })
                    && (if hi_in { v <= hi } else { v < hi });
                if !ok {
                    return Err(sounding_error(
                        name,
                        line_no,
                        format!(
                            "{column} = {text} is outside the allowed range {}{lo}, {hi}{} {unit}",
                            if lo_in { '[' } else { '(' },
                            if hi_in { ']' } else { ')' }
                        ),
                    ));
                }
                Ok(Some(v))
            };
        let altitude_m = cell(cols.altitude, "altitude_m", ALTITUDE)?
            .ok_or_else(|| sounding_error(name, line_no, "altitude_m is missing"))?;
        if let Some((previous, previous_line)) = last {
            if altitude_m <= previous {
                return Err(sounding_error(
                    name,
                    line_no,
                    format!(
                        "altitude_m = {altitude_m} is not above {previous} of line {previous_line} (altitudes must increase strictly)"
                    ),
                ));
            }
        }
        last = Some((altitude_m, line_no));
        let speed = cell(cols.speed, "speed_m_s", SPEED)?;
        let from = cell(cols.from, "from_deg", FROM)?;
        let north = cell(cols.north, "north_m_s", COMPONENT)?;
        let east = cell(cols.east, "east_m_s", COMPONENT)?;
        let components = match (speed, from, north, east) {
            (Some(s), Some(f), _, _) => Some(components_from(s, f)),
            (_, _, Some(n), Some(e)) => Some((n, e)),
            _ => None,
        };
        if let Some((north_m_s, east_m_s)) = components {
            wind.push(WindLevel {
                altitude_m,
                north_m_s,
                east_m_s,
                line: line_no,
            });
        }
        let t = cell(cols.temperature, "temperature_k", TEMPERATURE)?;
        let p = cell(cols.pressure, "pressure_pa", PRESSURE)?;
        if let (Some(temperature_k), Some(pressure_pa)) = (t, p) {
            thermo.push(ThermoLevel {
                altitude_m,
                temperature_k,
                pressure_pa,
                mixing_ratio_kg_kg: None,
                line: line_no,
            });
        }
    }
    if columns.is_none() {
        return Err(sounding_error(
            name,
            0,
            "no header line (e.g. altitude_m,speed_m_s,from_deg)",
        ));
    }
    Sounding::new(name.to_string(), StationInfo::default(), wind, thermo)
}

fn header(cells: &[&str], name: &str, line: usize) -> Result<Columns, AtmosError> {
    let mut c = Columns::default();
    for (i, cell) in cells.iter().enumerate() {
        let slot = match cell.to_ascii_lowercase().as_str() {
            "altitude_m" => &mut c.altitude,
            "speed_m_s" => &mut c.speed,
            "from_deg" => &mut c.from,
            "north_m_s" => &mut c.north,
            "east_m_s" => &mut c.east,
            "temperature_k" => &mut c.temperature,
            "pressure_pa" => &mut c.pressure,
            _ => continue,
        };
        if slot.is_some() {
            return Err(sounding_error(
                name,
                line,
                format!("column {cell} appears twice in the header"),
            ));
        }
        *slot = Some(i);
    }
    if c.altitude.is_none() {
        return Err(sounding_error(
            name,
            line,
            "the header has no altitude_m column",
        ));
    }
    let polar = c.speed.is_some() || c.from.is_some();
    let cartesian = c.north.is_some() || c.east.is_some();
    if polar && cartesian {
        return Err(sounding_error(
            name,
            line,
            "give the wind as speed_m_s,from_deg or as north_m_s,east_m_s, not both",
        ));
    }
    for (a, b, an, bn) in [
        (c.speed, c.from, "speed_m_s", "from_deg"),
        (c.north, c.east, "north_m_s", "east_m_s"),
    ] {
        if a.is_some() != b.is_some() {
            let missing = if a.is_none() { an } else { bn };
            return Err(sounding_error(
                name,
                line,
                format!("the header has no {missing} column to complete the wind"),
            ));
        }
    }
    if c.temperature.is_some() != c.pressure.is_some() {
        return Err(sounding_error(
            name,
            line,
            "temperature_k and pressure_pa go together",
        ));
    }
    if !polar && !cartesian && c.temperature.is_none() {
        return Err(sounding_error(
            name,
            line,
            "the header has neither wind columns (speed_m_s,from_deg or north_m_s,east_m_s) nor temperature_k,pressure_pa",
        ));
    }
    Ok(c)
}
