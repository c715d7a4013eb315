//! An isothermal exponential atmosphere.
//!
//! ```text
//! ρ(h) = ρ0 · exp(−h / H),   T = T_iso,   P = ρ·R*·T / M,   a = (γ·R*·T / M)^½,   μ = Sutherland(T)
//! ```
//!
//! The pressure follows the ideal-gas law; it is hydrostatically consistent only when
//! H = R*·T / (M·g0) (see [`Exponential::isothermal`]). With γ = 1.4 and Sutherland's law of
//! US76 (eq. 51).

use edl_core::limits::Bounds;
use serde::{Deserialize, Serialize};

use crate::us76::constants::{G0, GAMMA, GAS_CONSTANT, M0};
use crate::us76::sutherland_viscosity;
use crate::{AtmosError, Atmosphere, AtmosphereState};

/// Allowed range of `surface_density_kg_m3` (Venus's surface has 65 kg/m³).
pub const SURFACE_DENSITY_BOUNDS: Bounds = Bounds::closed(1e-9, 1e3, "kg/m³");
/// Allowed range of `scale_height_m` (Earth 7.2 km, Mars 11 km, Venus 16 km).
pub const SCALE_HEIGHT_BOUNDS: Bounds = Bounds::closed(100.0, 1e6, "m");
/// Allowed range of `temperature_k`.
pub const TEMPERATURE_BOUNDS: Bounds = Bounds::closed(1.0, 1e4, "K");
/// Allowed range of `molar_mass_kg_mol` (atomic hydrogen 0.001, CO2 0.044).
pub const MOLAR_MASS_BOUNDS: Bounds = Bounds::closed(1e-3, 1.0, "kg/mol");

fn default_molar_mass() -> f64 {
    M0 * 1e-3
}

/// ρ = ρ0·exp(−h/H) at constant temperature. In case files:
/// `Exponential((surface_density_kg_m3: 1.225, scale_height_m: 7200.0, temperature_k: 288.15))`.
/// Allowed ranges: ρ0 1e-9 … 1000 kg/m³, H 100 m … 1000 km, T 1 … 10 000 K, M 0.001 … 1 kg/mol.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Exponential {
    /// Density at altitude 0, ρ0 [kg/m³] (1e-9 … 1000).
    pub surface_density_kg_m3: f64,
    /// Density scale height H \[m\] (100 … 1e6).
    pub scale_height_m: f64,
    /// The constant temperature \[K\] (1 … 10 000).
    pub temperature_k: f64,
    /// Mean molar mass [kg/mol] (0.001 … 1). Default: US76's M0 = 0.0289644 kg/mol.
    #[serde(default = "default_molar_mass")]
    pub molar_mass_kg_mol: f64,
}

impl Exponential {
    /// An exponential atmosphere with the given sea-level density, scale height and temperature
    /// (molar mass M0). Not validated: see [`Exponential::validate`].
    pub fn new(surface_density_kg_m3: f64, scale_height_m: f64, temperature_k: f64) -> Self {
        Exponential {
            surface_density_kg_m3,
            scale_height_m,
            temperature_k,
            molar_mass_kg_mol: default_molar_mass(),
        }
    }

    /// The hydrostatically consistent isothermal atmosphere at temperature `temperature_k`
    /// through the sea-level state of US76 (ρ0 = 1.225 kg/m³): H = R*·T / (M0·g0).
    pub fn isothermal(temperature_k: f64) -> Self {
        let scale_height_m = GAS_CONSTANT * temperature_k / (M0 * G0);
        Exponential::new(1.225, scale_height_m, temperature_k)
    }

    /// Rejects a parameter outside its allowed range ([`SURFACE_DENSITY_BOUNDS`],
    /// [`SCALE_HEIGHT_BOUNDS`], [`TEMPERATURE_BOUNDS`], [`MOLAR_MASS_BOUNDS`]; NaN and
    /// infinity never lie in a range).
    pub fn validate(&self) -> Result<(), AtmosError> {
        let checks = [
            (
                "surface_density_kg_m3",
                self.surface_density_kg_m3,
                SURFACE_DENSITY_BOUNDS,
            ),
            ("scale_height_m", self.scale_height_m, SCALE_HEIGHT_BOUNDS),
            ("temperature_k", self.temperature_k, TEMPERATURE_BOUNDS),
            (
                "molar_mass_kg_mol",
                self.molar_mass_kg_mol,
                MOLAR_MASS_BOUNDS,
            ),
        ];
        for (name, value, bounds) in checks {
            AtmosError::check_parameter(name, value, bounds)?;
        }
        Ok(())
    }
}

impl Atmosphere for Exponential {
    /// Any finite altitude whose density is finite (h > −700·H or so); errors otherwise, and
    /// for invalid parameters.
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        if !altitude_m.is_finite() {
            return Err(AtmosError::NotFinite {
                quantity: "altitude_m",
                value: altitude_m,
            });
        }
        self.validate()?;
        let density = self.surface_density_kg_m3 * (-altitude_m / self.scale_height_m).exp();
        if !density.is_finite() {
            return Err(AtmosError::OutOfRange { altitude_m });
        }
        // R* is per kmol: M [kg/mol] · 1000 = M [kg/kmol].
        let rt_over_m = GAS_CONSTANT * self.temperature_k / (self.molar_mass_kg_mol * 1e3);
        Ok(AtmosphereState {
            temperature_k: self.temperature_k,
            pressure_pa: density * rt_over_m,
            density_kg_m3: density,
            speed_of_sound_m_s: (GAMMA * rt_over_m).sqrt(),
            dynamic_viscosity_pa_s: Some(sutherland_viscosity(self.temperature_k)),
            molar_mass_kg_mol: self.molar_mass_kg_mol,
        })
    }
}
