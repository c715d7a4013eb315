//! The University of Wyoming TEXT:LIST sounding listing (weather.uwyo.edu, "Text: List").
//!
//! # Layout
//!
//! ```text
//! <H2>08495 LXGB Gibraltar Observations at 12Z 01 Jun 2020</H2>      (title, optional)
//! <PRE>                                                                (HTML lines: ignored)
//! -----------------------------------------------------------------------------
//!    PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV
//!     hPa     m      C      C      %    g/kg    deg   knot     K      K      K
//! -----------------------------------------------------------------------------
//!  1000.0     95                                                               
//!  1014.0      3   22.8   12.8     53   9.24    260      1  294.8  321.6  296.4
//! </PRE><H3>Station information and sounding indices</H3><PRE>
//!                          Station identifier: LXGB
//!                              Station number: 08495
//!                            Observation time: 200601/1200
//!                            Station latitude: 36.15
//!                           Station longitude: -5.33
//!                           Station elevation: 3.0
//! ```
//!
//! The table is fixed-width: every column is 7 characters wide and its values are right-aligned
//! under the column's name. The reader takes the columns from the header line itself: column k
//! spans the characters after the end of name k−1 up to the end of name k, so a listing with
//! fewer or reordered columns is read correctly. A column left blank in a row is a **missing
//! value** (UWyo leaves blank what the radiosonde did not report: the wind of a level, or
//! everything but pressure and height of a mandatory level below the ground). Lines before the
//! header are ignored except the title (a line containing `Observations at`, HTML tags removed);
//! the dashed line under the units opens the table, which ends at the first empty line, dashed
//! line, or line starting with `<`. After it, lines `name: value` of the "Station information
//! and sounding indices" block are read for `Station identifier`, `Station number`,
//! `Observation time`, `Station latitude`, `Station longitude` and `Station elevation`
//! ([`super::StationInfo`]; the station number must be digits, the observation time
//! `yymmdd/hhmm` with a valid month, day, hour and minute, the latitude within ±90°, the
//! longitude within ±360°, the numbers finite); the sounding indices are ignored. One sounding per file: a second
//! header is an error.
//!
//! # Units and conversions
//!
//! | column | unit in file | used as | conversion | allowed range in file |
//! |---|---|---|---|---|
//! | `PRES` | hPa | pressure | × 100 → Pa | (0, 1100] |
//! | `HGHT` | geopotential metre | altitude | z = R_E·H/(R_E − H), R_E = 6 356 766 m | [−1000, 100 000] |
//! | `TEMP` | °C | temperature | + 273.15 → K | [−150, 100] |
//! | `MIXR` | g/kg | mixing ratio | × 1e-3 → kg/kg | [0, 100] |
//! | `DRCT` | degrees, direction the wind blows FROM, clockwise from north | direction | 360 means north (= 0) | [0, 360] |
//! | `SKNT` | knot | speed | × 1852/3600 → m/s (exact) | [0, 1000] |
//!
//! `DWPT`, `RELH`, `THTA`, `THTE`, `THTV` (and any other column) must be numbers where present
//! and are not used. The geopotential-to-geometric conversion is that of US76 (its eq. 18
//! inverted, with its effective Earth radius r0 = 6 356 766 m, [`geopotential_to_geometric_m`]);
//! radiosonde heights are geopotential heights, the simulations' altitudes geometric (at 30 km
//! the two differ by 142 m). A wind of speed s from direction φ has components
//! (north, east) = −s·(cos φ, sin φ) ([`super::components_from`]): 25 kn from 270° (a westerly)
//! is (0, +12.861) m/s.
//!
//! # Rows with missing values, and errors
//!
//! - a row without `HGHT` is skipped (it cannot be placed);
//! - a row with `DRCT` and `SKNT` is a wind level ([`super::WindLevel`]); a row missing either
//!   is skipped for the wind;
//! - a row with `PRES` and `TEMP` is a thermodynamic level ([`super::ThermoLevel`]); a row
//!   missing either is skipped for the thermodynamics (`MIXR` is optional);
//! - the heights of the rows (those that have one) must increase strictly;
//! - a non-numeric value, a value outside its range, text outside the columns, or a height not
//!   above the previous row's is an [`crate::AtmosError::InvalidSounding`] with the line number
//!   (1-based, of the file);
//! - a file without the header line, without a `HGHT` column, or without any level is an error.

use crate::AtmosError;
use crate::us76::constants::EARTH_RADIUS_M;

use super::{
    KNOT_M_S, Sounding, StationInfo, ThermoLevel, WindLevel, components_from, sounding_error,
};

/// Geometric altitude \[m\] of a geopotential height `h_m` \[m\]: z = R_E·H/(R_E − H),
/// R_E = 6 356 766 m (US76's r0).
#[inline]
pub fn geopotential_to_geometric_m(h_m: f64) -> f64 {
    EARTH_RADIUS_M * h_m / (EARTH_RADIUS_M - h_m)
}

/// Whether `line` is the column header of a listing (`PRES` first, `HGHT` in it).
pub fn is_header_line(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with("PRES") && t.contains("HGHT")
}

fn is_dashes(line: &str) -> bool {
    let t = line.trim();
    t.len() >= 10 && t.bytes().all(|b| b == b'-')
}

/// `line` with HTML tags (`<...>`) removed, trimmed.
fn strip_tags(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut in_tag = false;
    for c in line.chars() {
        match c {
            '<' => in_tag = true,
            '>' if in_tag => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out.trim().to_string()
}

/// The columns of the table: (name, first byte, one past the last byte).
struct Columns {
    spans: Vec<(String, usize, usize)>,
    pres: Option<usize>,
    hght: usize,
    temp: Option<usize>,
    mixr: Option<usize>,
    drct: Option<usize>,
    sknt: Option<usize>,
}

impl Columns {
    fn from_header(line: &str, name: &str, line_no: usize) -> Result<Columns, AtmosError> {
        let mut spans = Vec::new();
        let mut start = 0;
        let mut pos = 0;
        for word in line.split_whitespace() {
            // `word` is a sub-slice of `line`: find its end after `pos`.
            let at = line[pos..].find(word).map_or(pos, |k| pos + k);
            let end = at + word.len();
            spans.push((word.to_ascii_uppercase(), start, end));
            start = end;
            pos = end;
        }
        let find = |n: &str| spans.iter().position(|(w, _, _)| w == n);
        let hght = find("HGHT")
            .ok_or_else(|| sounding_error(name, line_no, "the header has no HGHT column"))?;
        Ok(Columns {
            pres: find("PRES"),
            hght,
            temp: find("TEMP"),
            mixr: find("MIXR"),
            drct: find("DRCT"),
            sknt: find("SKNT"),
            spans,
        })
    }
}

/// Parses a listing (layout in the [module docs](self)); `name` is used in error messages.
pub fn parse(text: &str, name: &str) -> Result<Sounding, AtmosError> {
    enum Stage {
        Before,
        Header { units_seen: bool },
        Table,
        After,
    }
    let mut stage = Stage::Before;
    let mut columns: Option<Columns> = None;
    let mut station = StationInfo::default();
    let mut wind = Vec::new();
    let mut thermo = Vec::new();
    let mut last_height: Option<(f64, usize)> = None;
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim_end();
        if is_header_line(line) {
            if columns.is_some() {
                return Err(sounding_error(
                    name,
                    line_no,
                    "a second sounding in the file (one sounding per file)",
                ));
            }
            columns = Some(Columns::from_header(line, name, line_no)?);
            stage = Stage::Header { units_seen: false };
            continue;
        }
        match stage {
            Stage::Before => {
                if station.title.is_none() && line.contains("Observations at") {
                    station.title = Some(strip_tags(line));
                }
            }
            Stage::Header { units_seen } => {
                if is_dashes(line) {
                    stage = Stage::Table;
                } else if !units_seen {
                    stage = Stage::Header { units_seen: true };
                } else {
                    return Err(sounding_error(
                        name,
                        line_no,
                        "expected the dashed line under the units line of the header",
                    ));
                }
            }
            Stage::Table => {
                if line.trim().is_empty() || is_dashes(line) || line.trim_start().starts_with('<') {
                    stage = Stage::After;
                    continue;
                }
                let Some(cols) = &columns else {
                    continue;
                };
                let row = read_row(line, cols, name, line_no)?;
                let Some(h) = row.hght else { continue };
                if let Some((previous, previous_line)) = last_height {
                    if h <= previous {
                        return Err(sounding_error(
                            name,
                            line_no,
                            format!(
                                "HGHT = {h} m is not above {previous} m of line {previous_line} (heights must increase)"
                            ),
                        ));
                    }
                }
                last_height = Some((h, line_no));
                let altitude_m = geopotential_to_geometric_m(h);
                if let (Some(from), Some(knots)) = (row.drct, row.sknt) {
                    let (north_m_s, east_m_s) = components_from(knots * KNOT_M_S, from);
                    wind.push(WindLevel {
                        altitude_m,
                        north_m_s,
                        east_m_s,
                        line: line_no,
                    });
                }
                if let (Some(p), Some(t)) = (row.pres, row.temp) {
                    thermo.push(ThermoLevel {
                        altitude_m,
                        temperature_k: t + 273.15,
                        pressure_pa: p * 100.0,
                        mixing_ratio_kg_kg: row.mixr.map(|m| m * 1e-3),
                        line: line_no,
                    });
                }
            }
            Stage::After => read_station_line(line, &mut station, name, line_no)?,
        }
    }
    if columns.is_none() {
        return Err(sounding_error(
            name,
            0,
            "no header line `PRES HGHT TEMP ...` (not a University of Wyoming TEXT:LIST listing)",
        ));
    }
    Sounding::new(name.to_string(), station, wind, thermo)
}

/// The values used from one row (None: blank).
struct Row {
    pres: Option<f64>,
    hght: Option<f64>,
    temp: Option<f64>,
    mixr: Option<f64>,
    drct: Option<f64>,
    sknt: Option<f64>,
}

/// (column, allowed range \[lo, hi\] (lo exclusive when the flag is set), unit).
const RANGES: [(&str, f64, f64, bool, &str); 6] = [
    ("PRES", 0.0, 1100.0, true, "hPa"),
    ("HGHT", -1000.0, 100_000.0, false, "m"),
    ("TEMP", -150.0, 100.0, false, "C"),
    ("MIXR", 0.0, 100.0, false, "g/kg"),
    ("DRCT", 0.0, 360.0, false, "deg"),
    ("SKNT", 0.0, 1000.0, false, "knot"),
];

fn read_row(line: &str, cols: &Columns, name: &str, line_no: usize) -> Result<Row, AtmosError> {
    let last_end = cols.spans.last().map_or(0, |s| s.2);
    if let Some(rest) = line.get(last_end..) {
        if !rest.trim().is_empty() {
            return Err(sounding_error(
                name,
                line_no,
                format!("text {:?} beyond the last column", rest.trim()),
            ));
        }
    }
    let mut values = Vec::with_capacity(cols.spans.len());
    for (column, start, end) in &cols.spans {
        let end = (*end).min(line.len());
        let start = (*start).min(end);
        let cell = line.get(start..end).ok_or_else(|| {
            sounding_error(
                name,
                line_no,
                format!("column {column}: not plain ASCII text"),
            )
        })?;
        let cell = cell.trim();
        if cell.is_empty() {
            values.push(None);
            continue;
        }
        let value: f64 = cell.parse().map_err(|_| {
            sounding_error(
                name,
                line_no,
                format!("column {column} = {cell:?} is not a number"),
            )
        })?;
        if !value.is_finite() {
            return Err(sounding_error(
                name,
                line_no,
                format!("column {column} = {cell:?} is not finite"),
            ));
        }
        if let Some((_, lo, hi, open, unit)) = RANGES.iter().find(|r| r.0 == column) {
            let above_lo = if *open { value > *lo } else { value >= *lo };
            if !(above_lo && value <= *hi) {
                let open_bracket = if *open { '(' } else { '[' };
                return Err(sounding_error(
                    name,
                    line_no,
                    format!(
                        "column {column} = {value} {unit} is outside the allowed range {open_bracket}{lo}, {hi}] {unit}"
                    ),
                ));
            }
        }
        values.push(Some(value));
    }
    let get = |i: Option<usize>| i.and_then(|i| values.get(i).copied().flatten());
    Ok(Row {
        pres: get(cols.pres),
        hght: get(Some(cols.hght)),
        temp: get(cols.temp),
        mixr: get(cols.mixr),
        drct: get(cols.drct).map(|d| if d == 360.0 { 0.0 } else { d }),
        sknt: get(cols.sknt),
    })
}

/// Whether `value` is a UWyo observation time `yymmdd/hhmm` (UTC) with a valid month, day,
/// hour and minute.
fn is_observation_time(value: &str) -> bool {
    let b = value.as_bytes();
    if b.len() != 11 || b[6] != b'/' {
        return false;
    }
    let digits = |r: std::ops::Range<usize>| -> Option<u32> {
        b[r].iter().try_fold(0u32, |acc, &c| {
            c.is_ascii_digit().then(|| acc * 10 + u32::from(c - b'0'))
        })
    };
    match (
        digits(0..2),
        digits(2..4),
        digits(4..6),
        digits(7..9),
        digits(9..11),
    ) {
        (Some(_), Some(month), Some(day), Some(hour), Some(minute)) => {
            (1..=12).contains(&month) && (1..=31).contains(&day) && hour < 24 && minute < 60
        }
        _ => false,
    }
}

fn read_station_line(
    line: &str,
    station: &mut StationInfo,
    name: &str,
    line_no: usize,
) -> Result<(), AtmosError> {
    let text = strip_tags(line);
    let Some((key, value)) = text.split_once(':') else {
        return Ok(());
    };
    let value = value.trim();
    let number = |what: &str| -> Result<f64, AtmosError> {
        value
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                sounding_error(name, line_no, format!("{what} = {value:?} is not a number"))
            })
    };
    match key.trim() {
        "Station identifier" => station.identifier = Some(value.to_string()),
        "Station number" => {
            // a WMO block and station number: digits only (UWyo prints five)
            if value.is_empty() || value.len() > 10 || !value.bytes().all(|b| b.is_ascii_digit()) {
                return Err(sounding_error(
                    name,
                    line_no,
                    format!(
                        "Station number = {value:?} is not a WMO station number (1 to 10 digits)"
                    ),
                ));
            }
            station.number = Some(value.to_string());
        }
        "Observation time" => {
            if !is_observation_time(value) {
                return Err(sounding_error(
                    name,
                    line_no,
                    format!(
                        "Observation time = {value:?} is not yymmdd/hhmm (month 1-12, day 1-31, \
                         hour 0-23, minute 0-59)"
                    ),
                ));
            }
            station.observation_time = Some(value.to_string());
        }
        "Station latitude" => {
            let v = number("Station latitude")?;
            if !(-90.0..=90.0).contains(&v) {
                return Err(sounding_error(
                    name,
                    line_no,
                    format!("Station latitude = {v} is outside [-90, 90] deg"),
                ));
            }
            station.latitude_deg = Some(v);
        }
        "Station longitude" => {
            let v = number("Station longitude")?;
            if !(-360.0..=360.0).contains(&v) {
                return Err(sounding_error(
                    name,
                    line_no,
                    format!("Station longitude = {v} is outside [-360, 360] deg"),
                ));
            }
            station.longitude_deg = Some(v);
        }
        "Station elevation" => station.elevation_m = Some(number("Station elevation")?),
        _ => {}
    }
    Ok(())
}
