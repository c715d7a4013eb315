//! The atmosphere of a case file.
//!
//! ```text
//! atmosphere: Us76,
//! atmosphere: Exponential((surface_density_kg_m3: 1.225, scale_height_m: 7200.0, temperature_k: 288.15)),
//! atmosphere: Table(path: "soundings/esrange.csv"),
//! atmosphere: Constant(density_kg_m3: 1.2, speed_of_sound_m_s: 340.0),
//! atmosphere: Sounding(path: "soundings/el_arenosillo.txt"),
//! atmosphere: Sounding(path: "sounding.csv", format: Csv, blending_height_m: 5000.0),
//! ```
//!
//! `Sounding` takes temperature and pressure from a sounding file (UWyo TEXT:LIST or CSV,
//! [`crate::sounding`]; `format` default `Auto`) below its top and blends them into US76 above
//! over `blending_height_m` (default 10 000 m, [100, 100 000] m): [`crate::blended`]. Below
//! the sounding's lowest level it is an error. A file serving as both wind and atmosphere is
//! parsed once when both are loaded through the same [`SoundingFiles`]
//! ([`AtmosphereModel::load_with`], [`crate::WindProfile::load_with`]).
//!
//! For a simulation, resolve the model once with [`AtmosphereModel::load`] (which reads a
//! sounding file relative to the case file's folder, the only file access) and evaluate the
//! [`LoadedAtmosphere`]. `AtmosphereModel` itself is only the description: it has no `state()`.

use std::path::Path;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::blended::{DEFAULT_BLENDING_HEIGHT_M, SoundingAtmosphere};
use crate::constant::ConstantAir;
use crate::sounding::{SoundingFiles, SoundingFormat, resolve_path};
use crate::{AtmosError, Atmosphere, AtmosphereState, Exponential, Tabulated, Us76};

fn default_blending_height() -> f64 {
    DEFAULT_BLENDING_HEIGHT_M
}

/// The choice of atmosphere in a case file. Default: `Us76`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum AtmosphereModel {
    /// The US Standard Atmosphere 1976, −5 km to 1000 km; out of range is an error.
    #[default]
    Us76,
    /// An isothermal exponential atmosphere.
    Exponential(Exponential),
    /// A sounding file (format in [`Tabulated`]); out of its range is an error.
    Table {
        /// Path of the CSV file; relative paths are relative to the case file's folder when
        /// loaded with [`AtmosphereModel::load`].
        path: String,
    },
    /// The same density and speed of sound at every altitude ([`ConstantAir`]).
    Constant {
        /// Density \[kg/m³\], [0, 1000].
        density_kg_m3: f64,
        /// Speed of sound \[m/s\], [1, 10 000].
        speed_of_sound_m_s: f64,
    },
    /// Temperature and pressure of a sounding file below its top, blended into US76 above
    /// ([`crate::blended`]); below its lowest level an error.
    Sounding {
        /// The file (UWyo TEXT:LIST or CSV); relative paths are relative to the case file's
        /// folder when loaded with [`AtmosphereModel::load`].
        path: String,
        /// `Uwyo`, `Csv` or `Auto` (the default: from the name and content).
        #[serde(default)]
        format: SoundingFormat,
        /// Height above the sounding's top over which it blends into US76 \[m\], [100, 1e5]
        /// (default 10 000).
        #[serde(default = "default_blending_height")]
        blending_height_m: f64,
    },
}

impl AtmosphereModel {
    /// Checks the parameters; for `Table`, reads and validates the file (relative to `base_dir`
    /// when given), so that a bad sounding is reported before a simulation starts.
    pub fn validate_in(&self, base_dir: Option<&Path>) -> Result<(), AtmosError> {
        self.load(base_dir).map(|_| ())
    }

    /// [`AtmosphereModel::validate_in`] relative to the working directory.
    pub fn validate(&self) -> Result<(), AtmosError> {
        self.validate_in(None)
    }

    /// Resolves the model for evaluation: reads a `Table` file (relative to `base_dir` when
    /// given) once.
    pub fn load(&self, base_dir: Option<&Path>) -> Result<LoadedAtmosphere, AtmosError> {
        self.load_with(base_dir, &mut SoundingFiles::new())
    }

    /// [`AtmosphereModel::load`], reading a `Sounding` file through `files` (parsed once when
    /// the wind reads the same file through the same `files`).
    pub fn load_with(
        &self,
        base_dir: Option<&Path>,
        files: &mut SoundingFiles,
    ) -> Result<LoadedAtmosphere, AtmosError> {
        match self {
            AtmosphereModel::Us76 => Ok(LoadedAtmosphere::Us76(Us76::new())),
            AtmosphereModel::Exponential(e) => {
                e.validate()?;
                Ok(LoadedAtmosphere::Exponential(*e))
            }
            AtmosphereModel::Table { path } => {
                let full = resolve_path(base_dir, path);
                Ok(LoadedAtmosphere::Tabulated(Arc::new(
                    Tabulated::from_csv_path(full)?,
                )))
            }
            AtmosphereModel::Constant {
                density_kg_m3,
                speed_of_sound_m_s,
            } => {
                let air = ConstantAir {
                    density_kg_m3: *density_kg_m3,
                    speed_of_sound_m_s: *speed_of_sound_m_s,
                };
                air.validate()?;
                Ok(LoadedAtmosphere::Constant(air))
            }
            AtmosphereModel::Sounding {
                path,
                format,
                blending_height_m,
            } => {
                if path.trim().is_empty() {
                    return Err(AtmosError::InvalidField {
                        field: "path".to_string(),
                        value: format!("{path:?}"),
                        reason: "is empty (the sounding file to read)".to_string(),
                    });
                }
                // before the file is read: a bad parameter needs no I/O to be reported
                AtmosError::check_parameter(
                    "blending_height_m",
                    *blending_height_m,
                    BLENDING_CHECK,
                )?;
                let sounding = files.get(base_dir, path, *format)?;
                let table = Tabulated::from_levels(sounding.require_thermo()?, sounding.source())?;
                Ok(LoadedAtmosphere::Sounding(Arc::new(
                    SoundingAtmosphere::new(table, *blending_height_m)?,
                )))
            }
        }
    }
}

use crate::blended::BLENDING_HEIGHT_BOUNDS as BLENDING_CHECK;

/// An [`AtmosphereModel`] ready for evaluation (enum dispatch, no file access).
#[derive(Clone, Debug)]
pub enum LoadedAtmosphere {
    /// The US Standard Atmosphere 1976.
    Us76(Us76),
    /// An exponential atmosphere.
    Exponential(Exponential),
    /// A sounding, shared between clones.
    Tabulated(Arc<Tabulated>),
    /// A uniform atmosphere.
    Constant(ConstantAir),
    /// A sounding blended into US76, shared between clones.
    Sounding(Arc<SoundingAtmosphere>),
}

impl Atmosphere for LoadedAtmosphere {
    #[inline]
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        match self {
            LoadedAtmosphere::Us76(a) => a.state(altitude_m),
            LoadedAtmosphere::Exponential(a) => a.state(altitude_m),
            LoadedAtmosphere::Tabulated(a) => a.state(altitude_m),
            LoadedAtmosphere::Constant(a) => a.state(altitude_m),
            LoadedAtmosphere::Sounding(a) => a.state(altitude_m),
        }
    }
}
