//! A uniform atmosphere: the same density and speed of sound at every altitude (analytic checks,
//! wind-tunnel-like cases).
//!
//! The other state variables follow from an ideal gas of dry air: T = a²/(γ R_air) with
//! γ = 1.4 and R_air = 287.053 J/(kg K) (the US76 values of γ and R*/M0), P = ρ R_air T.

use edl_core::limits::Bounds;
use serde::{Deserialize, Serialize};

use crate::{AtmosError, Atmosphere, AtmosphereState};

/// Allowed range of the density \[kg/m³\].
pub const CONSTANT_DENSITY_BOUNDS: Bounds = Bounds::closed(0.0, 1000.0, "kg/m³");
/// Allowed range of the speed of sound \[m/s\].
pub const CONSTANT_SPEED_OF_SOUND_BOUNDS: Bounds = Bounds::closed(1.0, 10_000.0, "m/s");

/// Ratio of specific heats of the dry-air ideal gas used for T and P.
const GAMMA: f64 = 1.4;
/// Specific gas constant of dry air \[J/(kg K)\] (US76: R* / M0 = 8314.32 / 28.9644).
const R_AIR: f64 = 8_314.32 / 28.964_4;

/// A uniform atmosphere. In case files: `Constant(density_kg_m3: 1.2, speed_of_sound_m_s: 340.0)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantAir {
    /// Density \[kg/m³\], [0, 1000].
    pub density_kg_m3: f64,
    /// Speed of sound \[m/s\], [1, 10 000].
    pub speed_of_sound_m_s: f64,
}

impl ConstantAir {
    /// Rejects a density or speed of sound outside its allowed range (NaN and infinity lie in
    /// none).
    pub fn validate(&self) -> Result<(), AtmosError> {
        for (name, value, bounds) in [
            ("density_kg_m3", self.density_kg_m3, CONSTANT_DENSITY_BOUNDS),
            (
                "speed_of_sound_m_s",
                self.speed_of_sound_m_s,
                CONSTANT_SPEED_OF_SOUND_BOUNDS,
            ),
        ] {
            AtmosError::check_parameter(name, value, bounds)?;
        }
        Ok(())
    }
}

impl Atmosphere for ConstantAir {
    #[inline]
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        if !altitude_m.is_finite() {
            return Err(AtmosError::NotFinite {
                quantity: "altitude",
                value: altitude_m,
            });
        }
        let a = self.speed_of_sound_m_s;
        let temperature_k = a * a / (GAMMA * R_AIR);
        Ok(AtmosphereState {
            temperature_k,
            pressure_pa: self.density_kg_m3 * R_AIR * temperature_k,
            density_kg_m3: self.density_kg_m3,
            speed_of_sound_m_s: a,
            dynamic_viscosity_pa_s: None,
            molar_mass_kg_mol: 0.028_964_4,
        })
    }
}
