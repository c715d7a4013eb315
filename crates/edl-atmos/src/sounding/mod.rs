//! Soundings: measured (or constructed) profiles of wind, temperature and pressure over
//! altitude, read from a file in one of two formats:
//!
//! - [`uwyo`]: the University of Wyoming TEXT:LIST listing (`PRES HGHT TEMP DWPT RELH MIXR
//!   DRCT SKNT THTA THTE THTV`; hPa, geopotential metres, °C, degrees from, knots), with its
//!   station header when present;
//! - [`csv`]: a documented CSV (`altitude_m` and either `speed_m_s,from_deg` or
//!   `north_m_s,east_m_s`, optional `temperature_k,pressure_pa`).
//!
//! A file is read once into a [`Sounding`]: SI levels of wind ([`WindLevel`]: geometric altitude,
//! north and east components of the velocity the air moves *towards*) and of thermodynamics
//! ([`ThermoLevel`]: geometric altitude, temperature, pressure), plus the station information of
//! the header ([`StationInfo`]). A wind profile ([`crate::WindProfile::Sounding`]) uses the wind
//! levels, an atmosphere ([`crate::AtmosphereModel::Sounding`], see [`crate::blended`]) the
//! thermodynamic ones. Rows with a missing value are kept for what they do have (the rule of each
//! format is in its module).
//!
//! **Format choice** ([`SoundingFormat`], case-file field `format`): `Uwyo`, `Csv`, or `Auto`
//! (the default): a file whose name ends in `.csv` (any case) is CSV; otherwise a file with a
//! line starting with `PRES` (leading blanks allowed) that also contains `HGHT` is UWyo, and any
//! other file is CSV.
//!
//! **Sharing**: a [`SoundingFiles`] remembers the files read while one simulation is set up, so
//! that a file serving both as wind and as atmosphere is parsed once (shared by [`Arc`]). Across
//! set-ups a file is read afresh, unless the set-ups share a [`SoundingCache`]: a study's runs
//! do (its files were read and checked before the first run, and a run draws one of them), so
//! that a 10 000-run Monte Carlo parses each sounding once, not 10 000 times. A file that fails
//! to read is not remembered (the next set-up reports the same error).

pub mod csv;
pub mod uwyo;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

use crate::AtmosError;

/// The format of a sounding file. In case files: `format: Uwyo`, `format: Csv`, or `Auto`
/// (the default; the rule is in the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[non_exhaustive]
pub enum SoundingFormat {
    /// From the file's name and content (the default).
    #[default]
    Auto,
    /// University of Wyoming TEXT:LIST ([`uwyo`]).
    Uwyo,
    /// The CSV format of [`csv`].
    Csv,
}

impl SoundingFormat {
    /// The format of `text` read from `path` (`Auto` resolved as the [module docs](self) say).
    pub fn resolve(self, path: &str, text: &str) -> SoundingFormat {
        match self {
            SoundingFormat::Auto => {
                if path.to_ascii_lowercase().ends_with(".csv") {
                    SoundingFormat::Csv
                } else if text.lines().any(uwyo::is_header_line) {
                    SoundingFormat::Uwyo
                } else {
                    SoundingFormat::Csv
                }
            }
            other => other,
        }
    }
}

/// One level of wind: geometric altitude and the horizontal velocity of the air (where it
/// moves *to*) in north and east components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindLevel {
    /// Geometric altitude \[m\].
    pub altitude_m: f64,
    /// North component \[m/s\].
    pub north_m_s: f64,
    /// East component \[m/s\].
    pub east_m_s: f64,
    /// The 1-based line of the file the level comes from.
    pub line: usize,
}

/// One level of thermodynamics: geometric altitude, temperature, pressure (and the water-vapour
/// mixing ratio where the file gives it; it is kept for reporting, the atmosphere is dry air).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermoLevel {
    /// Geometric altitude \[m\].
    pub altitude_m: f64,
    /// Temperature \[K\].
    pub temperature_k: f64,
    /// Pressure \[Pa\].
    pub pressure_pa: f64,
    /// Water-vapour mixing ratio \[kg/kg\], when given.
    pub mixing_ratio_kg_kg: Option<f64>,
    /// The 1-based line of the file the level comes from.
    pub line: usize,
}

/// What the header of a UWyo listing says about the launch (all optional: a file may have no
/// header, a CSV has none).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct StationInfo {
    /// The title line (`08495 LXGB Gibraltar Observations at 12Z 01 Jun 2020`), tags removed.
    pub title: Option<String>,
    /// `Station identifier` (ICAO-like letters).
    pub identifier: Option<String>,
    /// `Station number` (WMO block and station number).
    pub number: Option<String>,
    /// `Observation time` as written (`yymmdd/hhmm`, UTC).
    pub observation_time: Option<String>,
    /// `Station latitude` \[deg\], north positive.
    pub latitude_deg: Option<f64>,
    /// `Station longitude` \[deg\], east positive.
    pub longitude_deg: Option<f64>,
    /// `Station elevation` \[m\].
    pub elevation_m: Option<f64>,
}

/// A sounding read from a file, in SI units over geometric altitude.
#[derive(Clone, Debug, PartialEq)]
pub struct Sounding {
    source: String,
    station: StationInfo,
    wind: Vec<WindLevel>,
    thermo: Vec<ThermoLevel>,
}

pub(crate) fn sounding_error(path: &str, line: usize, reason: impl Into<String>) -> AtmosError {
    AtmosError::InvalidSounding {
        path: path.to_string(),
        line,
        reason: reason.into(),
    }
}

impl Sounding {
    /// A sounding from levels already in SI units (each list strictly increasing in altitude;
    /// the parsers guarantee it).
    pub(crate) fn new(
        source: String,
        station: StationInfo,
        wind: Vec<WindLevel>,
        thermo: Vec<ThermoLevel>,
    ) -> Result<Self, AtmosError> {
        if wind.is_empty() && thermo.is_empty() {
            return Err(sounding_error(
                &source,
                0,
                "the sounding has no levels (no row with a wind or a temperature and pressure)",
            ));
        }
        Ok(Sounding {
            source,
            station,
            wind,
            thermo,
        })
    }

    /// Reads a sounding file in the given format (`Auto`: see the [module docs](self)).
    pub fn from_path(path: impl AsRef<Path>, format: SoundingFormat) -> Result<Self, AtmosError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| AtmosError::Io {
            path: name.clone(),
            source,
        })?;
        Self::from_str_as(&text, &name, format)
    }

    /// Parses a sounding from text; `name` is used in error messages.
    pub fn from_str_as(text: &str, name: &str, format: SoundingFormat) -> Result<Self, AtmosError> {
        match format.resolve(name, text) {
            SoundingFormat::Csv => csv::parse(text, name),
            _ => uwyo::parse(text, name),
        }
    }

    /// The file (or name) the sounding was read from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The station information of the header (empty for a file without one).
    pub fn station(&self) -> &StationInfo {
        &self.station
    }

    /// The levels with a wind, strictly increasing in altitude (may be empty).
    pub fn wind_levels(&self) -> &[WindLevel] {
        &self.wind
    }

    /// The levels with temperature and pressure, strictly increasing in altitude (may be empty).
    pub fn thermo_levels(&self) -> &[ThermoLevel] {
        &self.thermo
    }

    /// The wind levels, or an error when the file has none (no wind columns, or no row with
    /// both direction and speed).
    pub fn require_wind(&self) -> Result<&[WindLevel], AtmosError> {
        if self.wind.is_empty() {
            return Err(sounding_error(
                &self.source,
                0,
                "the sounding has no wind (no row with both a direction and a speed)",
            ));
        }
        Ok(&self.wind)
    }

    /// The thermodynamic levels, or an error when there are fewer than two.
    pub fn require_thermo(&self) -> Result<&[ThermoLevel], AtmosError> {
        if self.thermo.len() < 2 {
            return Err(sounding_error(
                &self.source,
                0,
                format!(
                    "an atmosphere needs at least 2 levels with temperature and pressure, found {}",
                    self.thermo.len()
                ),
            ));
        }
        Ok(&self.thermo)
    }
}

/// Parsed soundings by (resolved path, format).
type Parsed = Vec<(PathBuf, SoundingFormat, Arc<Sounding>)>;

/// The sounding files read while one simulation is set up: the same file (same resolved path
/// and format) is parsed once and shared. Start a new one for each set-up
/// ([`SoundingFiles::new`], or [`SoundingCache::files`] to share files across set-ups).
#[derive(Debug, Default)]
pub struct SoundingFiles {
    files: Parsed,
    shared: Option<SoundingCache>,
}

impl SoundingFiles {
    /// An empty set.
    pub fn new() -> Self {
        SoundingFiles::default()
    }

    /// The sounding at `path` (relative to `base_dir` when given and `path` is relative),
    /// read on first request (or taken from the shared cache).
    pub fn get(
        &mut self,
        base_dir: Option<&Path>,
        path: &str,
        format: SoundingFormat,
    ) -> Result<Arc<Sounding>, AtmosError> {
        let full = resolve_path(base_dir, path);
        if let Some(s) = find(&self.files, &full, format) {
            return Ok(s);
        }
        let sounding = match &self.shared {
            Some(cache) => cache.get(&full, format)?,
            None => Arc::new(Sounding::from_path(&full, format)?),
        };
        self.files.push((full, format, Arc::clone(&sounding)));
        Ok(sounding)
    }

    /// Number of distinct files read.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether no file was read.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }
}

/// The parsed sounding of `full` in `format` among `files`.
fn find(files: &Parsed, full: &Path, format: SoundingFormat) -> Option<Arc<Sounding>> {
    files
        .iter()
        .find(|(p, f, _)| p == full && *f == format)
        .map(|(_, _, s)| Arc::clone(s))
}

/// Soundings parsed once and shared by many set-ups, across threads (a study's runs): clones
/// share one store. Only successful reads are kept; the store holds one entry per distinct
/// (path, format), so it grows no larger than the set of files the set-ups name.
#[derive(Clone, Debug, Default)]
pub struct SoundingCache {
    parsed: Arc<Mutex<Parsed>>,
}

impl SoundingCache {
    /// An empty cache.
    pub fn new() -> Self {
        SoundingCache::default()
    }

    /// A set of files for one set-up that reads through this cache.
    pub fn files(&self) -> SoundingFiles {
        SoundingFiles {
            files: Vec::new(),
            shared: Some(self.clone()),
        }
    }

    /// The sounding of `full` in `format`, parsed on first request. The file is parsed outside
    /// the lock (two threads asking for a new file at once may both parse it; the first one
    /// stored is kept: the same content).
    fn get(&self, full: &Path, format: SoundingFormat) -> Result<Arc<Sounding>, AtmosError> {
        // A panic elsewhere while holding the lock leaves the list intact (entries are pushed
        // whole): a poisoned lock is used as it is.
        let lookup = |parsed: &Mutex<Parsed>| {
            let guard = parsed.lock().unwrap_or_else(|p| p.into_inner());
            find(&guard, full, format)
        };
        if let Some(s) = lookup(&self.parsed) {
            return Ok(s);
        }
        let sounding = Arc::new(Sounding::from_path(full, format)?);
        let mut guard = self.parsed.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(s) = find(&guard, full, format) {
            return Ok(s);
        }
        guard.push((full.to_path_buf(), format, Arc::clone(&sounding)));
        Ok(sounding)
    }

    /// Number of distinct files parsed.
    pub fn len(&self) -> usize {
        self.parsed.lock().unwrap_or_else(|p| p.into_inner()).len()
    }

    /// Whether no file was parsed.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// `path` relative to `base_dir` when given and `path` is relative, else as it is.
pub(crate) fn resolve_path(base_dir: Option<&Path>, path: &str) -> PathBuf {
    match base_dir {
        Some(dir) if Path::new(path).is_relative() => dir.join(path),
        _ => PathBuf::from(path),
    }
}

/// 1 knot in m/s, exactly (1 international nautical mile = 1852 m, per hour).
pub const KNOT_M_S: f64 = 1852.0 / 3600.0;

/// The (north, east) components \[m/s\] of a wind of `speed` blowing FROM `from_deg`
/// (clockwise from north): (north, east) = −speed·(cos from, sin from).
#[inline]
pub fn components_from(speed: f64, from_deg: f64) -> (f64, f64) {
    let (s, c) = from_deg.to_radians().sin_cos();
    (-speed * c, -speed * s)
}
