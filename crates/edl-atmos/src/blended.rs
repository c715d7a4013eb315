//! The atmosphere of a sounding: the sounding's temperature and pressure below its top,
//! blended into US76 above.
//!
//! # Below the top
//!
//! The thermodynamic levels of the sounding ([`crate::sounding::ThermoLevel`]: rows with both
//! temperature and pressure) form a [`Tabulated`] atmosphere of dry air (molar mass
//! M0 = 28.9644 kg/kmol): T linear in altitude between levels, p the hydrostatic solution of a
//! layer of linear temperature through both levels, ρ = p/(R T) with R = R*/M0 =
//! 287.053 J/(kg K), a = √(γ R T), γ = 1.4, μ by Sutherland's law (see [`crate::tabulated`]).
//! The air is taken as dry: the mixing ratio (MIXR) is read and kept but not used; the
//! virtual-temperature correction it would bring, T_v ≈ T·(1 + 0.61 r), changes the density by
//! at most about 1 % in warm humid surface air (r = 0.016) and by less than 0.1 % above 5 km,
//! below the scatter of a sounding as a forecast of the air a descent meets.
//!
//! # Above the top
//!
//! With z_t the highest thermodynamic level, ΔT = T_s(z_t) − T_US76(z_t) and
//! r = p_s(z_t)/p_US76(z_t), and f(z) = max(0, 1 − (z − z_t)/H_b) falling linearly from 1 at
//! the top to 0 at z_t + H_b (H_b = `blending_height_m`, default 10 000 m, [100, 100 000] m):
//!
//! - T(z) = T_US76(z) + f(z)·ΔT,
//! - p(z) = p_US76(z)·r^f(z) (the ratio blended in ln p),
//! - ρ = p·M/(R* T) and a = √(γ R* T/M) with US76's molar mass M at z, μ by Sutherland's law
//!   where US76 defines it (below 86 km).
//!
//! The state is continuous at the top (f = 1: the sounding's values) and equal to US76 from
//! z_t + H_b up (f = 0); above 1000 km it is an error, as US76.
//!
//! # Below the lowest level
//!
//! An error ([`crate::AtmosError::OutsideTable`]), as the tabulated atmosphere: a sounding
//! starts at the station, and a case whose ground lies below it needs a sounding that reaches
//! down to its ground.

use crate::us76::constants::{GAMMA, GAS_CONSTANT};
use crate::us76::sutherland_viscosity;
use crate::{AtmosError, Atmosphere, AtmosphereState, Tabulated, Us76};

use edl_core::limits::Bounds;

/// Allowed range of `blending_height_m` \[m\].
pub const BLENDING_HEIGHT_BOUNDS: Bounds = Bounds::closed(100.0, 100_000.0, "m");
/// The default blending height \[m\].
pub const DEFAULT_BLENDING_HEIGHT_M: f64 = 10_000.0;

/// A sounding's atmosphere blended into US76 above its top.
#[derive(Clone, Debug)]
pub struct SoundingAtmosphere {
    table: Tabulated,
    us76: Us76,
    bottom_m: f64,
    top_m: f64,
    delta_t_k: f64,
    ln_pressure_ratio: f64,
    blending_height_m: f64,
}

impl SoundingAtmosphere {
    /// The blended atmosphere of a tabulated sounding (at least two levels) with blending
    /// height `blending_height_m` (in [`BLENDING_HEIGHT_BOUNDS`]).
    pub fn new(table: Tabulated, blending_height_m: f64) -> Result<Self, AtmosError> {
        AtmosError::check_parameter(
            "blending_height_m",
            blending_height_m,
            BLENDING_HEIGHT_BOUNDS,
        )?;
        let (bottom_m, top_m) = table.altitude_range_m();
        let us76 = Us76::new();
        let at_top = table.state(top_m)?;
        let reference = us76.state(top_m)?;
        Ok(SoundingAtmosphere {
            delta_t_k: at_top.temperature_k - reference.temperature_k,
            ln_pressure_ratio: (at_top.pressure_pa / reference.pressure_pa).ln(),
            table,
            us76,
            bottom_m,
            top_m,
            blending_height_m,
        })
    }

    /// The lowest and highest altitude of the sounding's thermodynamic levels \[m\].
    pub fn sounding_range_m(&self) -> (f64, f64) {
        (self.bottom_m, self.top_m)
    }

    /// The blending height H_b \[m\].
    pub fn blending_height_m(&self) -> f64 {
        self.blending_height_m
    }

    /// The sounding's table (below the top).
    pub fn table(&self) -> &Tabulated {
        &self.table
    }
}

impl Atmosphere for SoundingAtmosphere {
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        if !altitude_m.is_finite() {
            return Err(AtmosError::NotFinite {
                quantity: "altitude_m",
                value: altitude_m,
            });
        }
        if altitude_m < self.bottom_m {
            return Err(AtmosError::OutsideTable {
                altitude_m,
                min_m: self.bottom_m,
                max_m: 1e6,
            });
        }
        if altitude_m <= self.top_m {
            return self.table.state(altitude_m);
        }
        let us = self.us76.state(altitude_m)?;
        let f = 1.0 - (altitude_m - self.top_m) / self.blending_height_m;
        if f <= 0.0 {
            return Ok(us);
        }
        let t = us.temperature_k + f * self.delta_t_k;
        let p = us.pressure_pa * (f * self.ln_pressure_ratio).exp();
        let m = us.molar_mass_kg_mol * 1e3;
        let rt_over_m = GAS_CONSTANT * t / m;
        Ok(AtmosphereState {
            temperature_k: t,
            pressure_pa: p,
            density_kg_m3: p / rt_over_m,
            speed_of_sound_m_s: (GAMMA * rt_over_m).sqrt(),
            dynamic_viscosity_pa_s: us.dynamic_viscosity_pa_s.map(|_| sutherland_viscosity(t)),
            molar_mass_kg_mol: us.molar_mass_kg_mol,
        })
    }
}
