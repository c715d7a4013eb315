//! Wind: the velocity of the air relative to the rotating ground, over altitude.
//!
//! # Conventions
//!
//! The wind is horizontal, in local North-East-Down components: (north, east, 0) m/s, the
//! direction the air moves *towards*. Meteorological spellings (`ConstantFrom`, `TableFrom`,
//! soundings) give instead the speed s ≥ 0 and the direction φ the wind blows **from**, in
//! degrees clockwise from north (270°: a westerly, blowing towards the east); they are
//! converted level by level to (north, east) = −s·(cos φ, sin φ). Altitudes are geometric,
//! above the reference surface of the simulation.
//!
//! # Case-file spellings (field `wind`, [`WindProfile`])
//!
//! | spelling | units | ranges |
//! |---|---|---|
//! | `None` (default) | | |
//! | `Constant(north_m_s:, east_m_s:)` | m/s | [−1000, 1000] each |
//! | `ConstantFrom(speed_m_s:, from_deg:)` | m/s, deg | [0, 1000], [0, 360) |
//! | `Table(altitude_m: [..], north_m_s: [..], east_m_s: [..], surface_layer:)` | m, m/s | altitudes [−20 000, 1e7] strictly increasing, ≥ 1 level, equal lengths; components [−1000, 1000] |
//! | `TableFrom(altitude_m: [..], speed_m_s: [..], from_deg: [..], surface_layer:)` | m, m/s, deg | as `Table`; speeds [0, 1000], directions [0, 360) |
//! | `Sounding(path: "file", format: Auto \| Uwyo \| Csv, surface_layer:)` | | the file's formats and ranges in [`crate::sounding`] |
//!
//! `surface_layer` ([`SurfaceLayer`], optional): `None` (default), `PowerLaw(exponent:)`
//! ([0, 1]) or `LogLaw(roughness_length_m:)` ([1e-5, 10] m): below the lowest level the
//! wind falls to 0 at the ground ([`surface`]). A tabulated wind is linear in its components
//! between levels and holds the highest level above the table ([`table`]).
//!
//! # Perturbation and loading
//!
//! For studies, a [`WindPerturbation`] (field `wind_perturbation`: `speed_factor` [0, 100],
//! `rotation_deg` [−360, 360] clockwise from north, [`perturbation`]) scales and rotates every
//! level. A simulation resolves both once, before it starts, with [`WindProfile::load`] (or
//! [`WindProfile::load_with`], sharing sounding files with the atmosphere) into a
//! [`LoadedWind`], then calls [`LoadedWind::with_ground`] with the case's ground altitude and
//! evaluates [`LoadedWind::wind_ned`] without file access or allocation.
//!
//! Errors: a field out of range is [`AtmosError::InvalidWind`] naming the field relative to
//! the profile (`from_deg[0]`, `surface_layer.exponent`, `path`); a missing file
//! [`AtmosError::Io`] with its path; bad file content [`AtmosError::InvalidSounding`] with the
//! file's line.

mod loaded;
pub mod perturbation;
mod profile;
pub mod surface;
pub mod table;

use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;

pub use loaded::LoadedWind;
pub use perturbation::{ROTATION_BOUNDS, SPEED_FACTOR_BOUNDS, WindPerturbation};
pub use profile::{
    WIND_ALTITUDE_BOUNDS, WIND_DIRECTION_BOUNDS, WIND_SPEED_BOUNDS, WIND_SPEED_MAGNITUDE_BOUNDS,
    WindProfile,
};
pub use surface::{POWER_LAW_EXPONENT_BOUNDS, ROUGHNESS_LENGTH_BOUNDS, SurfaceLayer};
pub use table::WindTable;

use crate::AtmosError;
use crate::sounding::{SoundingFiles, components_from};

impl WindProfile {
    /// Checks the profile and reads any file it names (relative to `base_dir` when given, else
    /// to the working directory), so that a bad wind is reported before a simulation starts.
    pub fn validate_in(&self, base_dir: Option<&Path>) -> Result<(), AtmosError> {
        self.load(base_dir, &WindPerturbation::default())
            .map(|_| ())
    }

    /// Validates the profile and the perturbation, reads any file (relative to `base_dir`
    /// when given) and returns the perturbed wind ready for evaluation.
    pub fn load(
        &self,
        base_dir: Option<&Path>,
        perturbation: &WindPerturbation,
    ) -> Result<LoadedWind, AtmosError> {
        self.load_with(base_dir, perturbation, &mut SoundingFiles::new())
    }

    /// [`WindProfile::load`], reading a sounding file through `files` (parsed once when the
    /// atmosphere reads the same file through the same `files`).
    pub fn load_with(
        &self,
        base_dir: Option<&Path>,
        perturbation: &WindPerturbation,
        files: &mut SoundingFiles,
    ) -> Result<LoadedWind, AtmosError> {
        perturbation.validate()?;
        self.validate()?;
        let table = |altitude_m: Vec<f64>, levels: Vec<(f64, f64)>, layer: SurfaceLayer| {
            let (north, east) = levels
                .into_iter()
                .map(|(n, e)| perturbation.apply(n, e))
                .unzip();
            LoadedWind::Table(Arc::new(WindTable::new(altitude_m, north, east, layer)))
        };
        Ok(match self {
            WindProfile::None => LoadedWind::Calm,
            WindProfile::Constant {
                north_m_s,
                east_m_s,
            } => {
                let (n, e) = perturbation.apply(*north_m_s, *east_m_s);
                LoadedWind::Constant(Vector3::new(n, e, 0.0))
            }
            WindProfile::ConstantFrom {
                speed_m_s,
                from_deg,
            } => {
                let (n, e) = components_from(*speed_m_s, *from_deg);
                let (n, e) = perturbation.apply(n, e);
                LoadedWind::Constant(Vector3::new(n, e, 0.0))
            }
            WindProfile::Table {
                altitude_m,
                north_m_s,
                east_m_s,
                surface_layer,
            } => table(
                altitude_m.clone(),
                north_m_s
                    .iter()
                    .copied()
                    .zip(east_m_s.iter().copied())
                    .collect(),
                *surface_layer,
            ),
            WindProfile::TableFrom {
                altitude_m,
                speed_m_s,
                from_deg,
                surface_layer,
            } => table(
                altitude_m.clone(),
                speed_m_s
                    .iter()
                    .zip(from_deg)
                    .map(|(s, f)| components_from(*s, *f))
                    .collect(),
                *surface_layer,
            ),
            WindProfile::Sounding {
                path,
                format,
                surface_layer,
            } => {
                let sounding = files.get(base_dir, path, *format)?;
                let levels = sounding.require_wind()?;
                table(
                    levels.iter().map(|l| l.altitude_m).collect(),
                    levels.iter().map(|l| (l.north_m_s, l.east_m_s)).collect(),
                    *surface_layer,
                )
            }
        })
    }
}
