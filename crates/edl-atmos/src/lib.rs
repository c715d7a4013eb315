//! # edl-atmos: atmospheres for entry, descent and landing
//!
//! A self-contained implementation of the **US Standard Atmosphere 1976** (NOAA-S/T 76-1562,
//! NASA-TM-X-74335) from −5 km to **1000 km** geometric altitude, computed from the standard's
//! own equations — the seven layers to 86 km and, above, the four temperature segments and the
//! diffusion equations of N2, O, O2, Ar, He and H — plus an exponential atmosphere, a tabulated
//! atmosphere read from a CSV file, soundings (University of Wyoming TEXT:LIST or CSV) as wind
//! and as atmosphere blended into US76, and wind profiles. It depends only on `serde`,
//! `thiserror`, `nalgebra` and edl-core (for the allowed ranges of model parameters,
//! [`edl_core::limits`]) and can be used on its own.
//!
//! ```
//! use edl_atmos::{Atmosphere, Us76};
//!
//! // The standard's Table I (NOAA-S/T 76-1562) at four geometric altitudes: T [K], p [Pa],
//! // ρ [kg/m³], to the 5 printed digits (0.2 % above 86 km, where the crate's accuracy is
//! // stated below).
//! let us76 = Us76::new();
//! for (altitude_km, t_k, p_pa, rho_kg_m3, tolerance) in [
//!     (0.0, 288.15, 101_325.0, 1.225, 1e-4),
//!     (11.0, 216.774, 22_700.0, 0.3648, 1e-4),
//!     (86.0, 186.87, 0.37338, 6.958e-6, 1e-4),
//!     (1000.0, 1000.0, 7.5138e-9, 3.561e-15, 2e-3),
//! ] {
//!     let s = us76.state(altitude_km * 1e3)?;
//!     assert!((s.temperature_k - t_k).abs() < 0.01, "T at {altitude_km} km");
//!     assert!((s.pressure_pa / p_pa - 1.0).abs() < tolerance, "p at {altitude_km} km");
//!     assert!((s.density_kg_m3 / rho_kg_m3 - 1.0).abs() < tolerance, "ρ at {altitude_km} km");
//!     println!(
//!         "{altitude_km:6} km  T = {:8.3} K  p = {:.5e} Pa  rho = {:.5e} kg/m3  a = {:.2} m/s",
//!         s.temperature_k, s.pressure_pa, s.density_kg_m3, s.speed_of_sound_m_s
//!     );
//! }
//! # Ok::<(), edl_atmos::AtmosError>(())
//! ```
//!
//! ## What is where
//!
//! - [`Us76`] ([`us76`]): the standard; [`us76::constants`] holds every constant with the
//!   table it comes from; [`us76::lower`], [`us76::upper`] and [`us76::table`] give the
//!   equations and the numerical method.
//! - [`Exponential`] ([`exponential`]): ρ = ρ0·exp(−h/H) at a constant temperature.
//! - [`Tabulated`] ([`tabulated`], with the file format): a sounding (altitude, temperature,
//!   pressure and/or density) from a CSV file.
//! - [`Sounding`] ([`sounding`]): a sounding file read into SI levels of wind and
//!   thermodynamics, in the University of Wyoming TEXT:LIST format ([`sounding::uwyo`]: hPa,
//!   geopotential metres converted to geometric altitude, °C, degrees from, knots; the station
//!   header; blank columns are missing values) or the documented CSV ([`sounding::csv`]).
//!   [`SoundingFiles`] shares a file read for both wind and atmosphere, [`SoundingCache`] the
//!   files of many set-ups (a study's runs).
//! - [`SoundingAtmosphere`] ([`blended`]): a sounding's temperature and pressure below its top,
//!   blended into US76 above over a blending height.
//! - [`AtmosphereModel`] ([`model`]): the choice of one of these in a case file.
//! - [`WindProfile`] ([`wind`]): the wind of a case file, with its perturbation
//!   ([`WindPerturbation`]), surface layer ([`SurfaceLayer`]) and resolved form
//!   ([`LoadedWind`]).
//! - Allowed ranges of the case-file parameters: [`exponential::SURFACE_DENSITY_BOUNDS`] and
//!   its siblings, [`wind::WIND_SPEED_BOUNDS`], [`wind::WIND_SPEED_MAGNITUDE_BOUNDS`],
//!   [`wind::WIND_DIRECTION_BOUNDS`], [`wind::WIND_ALTITUDE_BOUNDS`],
//!   [`wind::POWER_LAW_EXPONENT_BOUNDS`], [`wind::ROUGHNESS_LENGTH_BOUNDS`],
//!   [`blended::BLENDING_HEIGHT_BOUNDS`]; `validate` rejects a value outside them with the
//!   range ([`AtmosError::parameter`] gives the field).
//! - [`AtmosError`]: the error type.
//!
//! ## Case-file spellings
//!
//! Atmosphere (field `atmosphere`):
//!
//! | spelling | meaning |
//! |---|---|
//! | `Us76` (default) | US Standard Atmosphere 1976, −5 km to 1000 km |
//! | `Exponential((surface_density_kg_m3:, scale_height_m:, temperature_k:))` | isothermal exponential |
//! | `Table(path: "file.csv")` | [`Tabulated`] CSV (altitude, T, p and/or ρ) |
//! | `Constant(density_kg_m3:, speed_of_sound_m_s:)` | uniform air |
//! | `Sounding(path: "file", format: Auto \| Uwyo \| Csv, blending_height_m: 10000.0)` | sounding below its top, US76 above ([`blended`]) |
//!
//! Wind (field `wind`; all directions in degrees clockwise from north; components are where
//! the air moves TO, `from_deg` where it comes FROM):
//!
//! | spelling | units, ranges |
//! |---|---|
//! | `None` (default) | |
//! | `Constant(north_m_s:, east_m_s:)` | m/s, [−1000, 1000] |
//! | `ConstantFrom(speed_m_s:, from_deg:)` | m/s [0, 1000], deg [0, 360) |
//! | `Table(altitude_m: [..], north_m_s: [..], east_m_s: [..], surface_layer:)` | geometric m [−20 000, 1e7] strictly increasing; m/s [−1000, 1000] |
//! | `TableFrom(altitude_m: [..], speed_m_s: [..], from_deg: [..], surface_layer:)` | as `Table`; speeds [0, 1000] m/s, directions [0, 360) deg; components interpolated |
//! | `Sounding(path: "file", format: Auto \| Uwyo \| Csv, surface_layer:)` | the wind levels of the file |
//!
//! `surface_layer`: `None` (default), `PowerLaw(exponent:)` in [0, 1] (1/7 over open terrain)
//! or `LogLaw(roughness_length_m:)` in [1e-5, 10] m (0.03 over grass), below the lowest level
//! down to the ground of [`LoadedWind::with_ground`] ([`wind::surface`]). A study's
//! `wind_perturbation: (speed_factor:, rotation_deg:)` scales ([0, 100]) and rotates
//! ([−360, 360] deg, clockwise) every level. Serialised through `serde_json::Value` the
//! profile round-trips losslessly, so studies override fields by JSON path
//! (`wind.Sounding.path`).
//!
//! ## Accuracy
//!
//! Asserted by the test `reference_data` on every row of `refdata/us76/reference_table.csv`
//! (an independent computation of the standard: 0.5 km steps to 86 km, 0.1 km to 200 km, 1 km
//! to 1000 km) and on every value of `published_levels.csv` (the standard's Table I at 26
//! levels, ≈ 5 significant figures). Measured worst errors (model − reference):
//!
//! | band | vs reference_table.csv: T, P, ρ | vs published_levels.csv: T, P, ρ |
//! |---|---|---|
//! | −5 to 86 km | 5e-7 K, 4.7e-9, 4.4e-9 | 4.9e-4 K, 7.0e-5, 2.1e-5 |
//! | 86 to 200 km | 2.7e-4 K, 4.8e-4, 5.2e-4 | 2.8e-3 K, 5.0e-5, 2.9e-4 |
//! | 200 to 1000 km | 5e-7 K, 7.3e-4, 7.8e-4 | 4.4e-3 K, 1.0e-3, 8.8e-4 |
//!
//! (tolerances: 0.01 K; 1e-5 relative below 86 km and 0.2 % above against the reference
//! table; 1e-4 below 86 km and 0.2 % above against the published levels). The published
//! temperatures are rounded to 0.01 K, densities to 4 digits above 86 km.
//!
//! **Where the two files disagree** (above 100 km, by up to 1.1e-3), this crate follows the
//! standard's equations as printed — in particular n = n_N2 in the diffusion coefficients of O
//! and O2, n = n_N2 + n_O + n_O2 for Ar and He, and M = M0 up to 100 km, M_N2 above, both in the
//! N2 equation and in the eddy-diffusion term (see [`us76::upper`]) — and thereby lands on the
//! published Table I: pressure within 6.3e-5 of it at every published level from 86 to 400 km
//! (the reference table is 2e-4 to 7e-4 below it from 110 km up, which the same code
//! reproduces only with a different choice of M in the eddy term above 100 km). Above 500 km
//! both files and this crate differ from Table I by a few 1e-4 (this crate: −3e-4 at 600 km to
//! −1.0e-3 at 1000 km in pressure), within the 0.2 % tolerance. Below 86 km the two files agree
//! to the printed digits and this crate matches the reference table to 5e-9.
//!
//! At exactly 86 km the closed form of the lower atmosphere is used (viscosity defined); just
//! above, the number densities of table 9. The two agree to 1.1e-5 in pressure and 2e-5 in
//! density, the consistency of the standard's own table 9 with its lower layers.
//!
//! ## Speed
//!
//! One evaluation takes about 30 ns of CPU time below 86 km and about 25-30 ns above
//! (criterion benchmark `atmosphere` in the repository's `benches`; targets 50 ns and 200 ns):
//! the lower atmosphere is closed-form, the upper atmosphere a table built once per process at
//! first use (a few milliseconds; [`Us76::warm_up`]).
//!
//! ## Conventions
//!
//! SI units throughout (m, K, Pa, kg/m³, m/s, Pa·s, kg/mol); altitudes are geometric. NaN or
//! infinite altitudes are always an error; altitudes outside a model's range are an error or
//! are clamped, as the caller's [`OutOfRange`] policy says. No function returns NaN.
#![warn(missing_docs)]

pub mod blended;
pub mod constant;
mod error;
pub mod exponential;
pub mod model;
pub mod sounding;
pub mod tabulated;
pub mod us76;
pub mod wind;

pub use blended::SoundingAtmosphere;
pub use constant::ConstantAir;
pub use error::AtmosError;
pub use exponential::Exponential;
pub use model::{AtmosphereModel, LoadedAtmosphere};
pub use sounding::{Sounding, SoundingCache, SoundingFiles, SoundingFormat, StationInfo};
pub use tabulated::Tabulated;
pub use us76::Us76;
pub use wind::{LoadedWind, SurfaceLayer, WindPerturbation, WindProfile};

use serde::{Deserialize, Serialize};

/// The state of the air at one altitude.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AtmosphereState {
    /// Kinetic temperature T \[K\].
    pub temperature_k: f64,
    /// Pressure P \[Pa\].
    pub pressure_pa: f64,
    /// Mass density ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Speed of sound [m/s] (above 86 km not defined by US76: (γ·P/ρ)^½, see [`us76`]).
    pub speed_of_sound_m_s: f64,
    /// Dynamic viscosity μ [Pa·s]; `None` where the model does not define it (US76 above 86 km).
    pub dynamic_viscosity_pa_s: Option<f64>,
    /// Mean molar mass M [kg/mol].
    pub molar_mass_kg_mol: f64,
}

/// An atmosphere: the state of the air at a geometric altitude \[m\].
pub trait Atmosphere {
    /// The state at `altitude_m` (geometric altitude above the reference surface \[m\]).
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError>;
}

impl<A: Atmosphere + ?Sized> Atmosphere for &A {
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        (**self).state(altitude_m)
    }
}

/// What to do with a finite altitude outside a model's range. NaN and infinite altitudes are
/// always errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[non_exhaustive]
pub enum OutOfRange {
    /// Return [`AtmosError::OutOfRange`] (or [`AtmosError::OutsideTable`]). The default.
    #[default]
    Error,
    /// Evaluate at the nearest end of the range (the state is held constant beyond it).
    Clamp,
}
