//! The US Standard Atmosphere 1976 from -5 km to 86 km: the seven layers of table 4.
//!
//! With geopotential height H = r0·Z / (r0 + Z) (eq. 18), the molecular-scale temperature is
//! linear in H within each layer b (eq. 23):
//!
//! ```text
//! T_M = T_M,b + L_M,b · (H − H_b)
//! ```
//!
//! and the hydrostatic equation integrates in closed form (eqs. 33a and 33b):
//!
//! ```text
//! P = P_b · [T_M,b / T_M]^(g0'·M0 / (R*·L_M,b))      if L_M,b ≠ 0
//! P = P_b · exp(−g0'·M0·(H − H_b) / (R*·T_M,b))      if L_M,b = 0
//! ```
//!
//! P_b and T_M,b are obtained by applying the same equations from P0, T0 at sea level, as the
//! standard does. Then ρ = P·M0 / (R*·T_M) (eq. 42), the kinetic temperature is
//! T = T_M · (M/M0) with the ratio M/M0 of table 8 between 80 and 86 km (linear between its
//! 0.5 km entries, 1 below 80 km), the speed of sound is C_s = (γ·R*·T_M / M0)^½ (eq. 50) and
//! the dynamic viscosity μ = β·T^{3/2} / (T + S) (eq. 51).
//!
//! Layer 0 (L = −6.5 K/km') is extended below sea level down to −5 km, as the standard's
//! Table I does.

use super::constants::{
    EARTH_RADIUS_M, G0, GAMMA, GAS_CONSTANT, LAYER_BASE_GEOPOTENTIAL_M, LAYER_LAPSE_RATE_K_PER_M,
    M0, MOLAR_MASS_RATIO, MOLAR_MASS_RATIO_START_M, MOLAR_MASS_RATIO_STEP_M, P0, SUTHERLAND_BETA,
    SUTHERLAND_S, T0,
};
use crate::AtmosphereState;

/// g0'·M0/R* [K/m'], the hydrostatic constant of eqs. 33a and 33b.
const HYDROSTATIC_CONSTANT: f64 = G0 * M0 / GAS_CONSTANT;

/// Precomputed base values of the seven layers.
#[derive(Debug)]
pub(crate) struct LowerLayers {
    base_h: [f64; 7],
    base_tm: [f64; 7],
    base_ln_tm: [f64; 7],
    base_ln_p: [f64; 7],
    lapse: [f64; 7],
    /// g0'·M0/(R*·L) for L ≠ 0; g0'·M0/(R*·T_M,b) for L = 0 (then used as −coefficient of ΔH).
    exponent: [f64; 7],
}

impl LowerLayers {
    /// Builds the base temperatures and pressures from sea level upward (eqs. 23, 33a, 33b).
    pub(crate) fn new() -> Self {
        let mut layers = LowerLayers {
            base_h: [0.0; 7],
            base_tm: [0.0; 7],
            base_ln_tm: [0.0; 7],
            base_ln_p: [0.0; 7],
            lapse: LAYER_LAPSE_RATE_K_PER_M,
            exponent: [0.0; 7],
        };
        let mut tm = T0;
        let mut p = P0;
        for b in 0..7 {
            let h_b = LAYER_BASE_GEOPOTENTIAL_M[b];
            let lapse = LAYER_LAPSE_RATE_K_PER_M[b];
            layers.base_h[b] = h_b;
            layers.base_tm[b] = tm;
            layers.base_ln_tm[b] = tm.ln();
            layers.base_ln_p[b] = p.ln();
            layers.exponent[b] = if lapse == 0.0 {
                HYDROSTATIC_CONSTANT / tm
            } else {
                HYDROSTATIC_CONSTANT / lapse
            };
            // Advance to the base of the next layer (the last one ends at H_7 = 84.852 km').
            let dh = LAYER_BASE_GEOPOTENTIAL_M[b + 1] - h_b;
            let tm_next = tm + lapse * dh;
            p = if lapse == 0.0 {
                p * (-HYDROSTATIC_CONSTANT * dh / tm).exp()
            } else {
                p * (tm / tm_next).powf(HYDROSTATIC_CONSTANT / lapse)
            };
            tm = tm_next;
        }
        layers
    }

    /// The state at geometric altitude `z_m` in [-5 km, 86 km] (not checked here).
    #[inline]
    pub(crate) fn state(&self, z_m: f64) -> AtmosphereState {
        let (tm, pressure) = self.molecular_temperature_pressure(z_m);
        let density = pressure * M0 / (GAS_CONSTANT * tm);
        let ratio = molar_mass_ratio(z_m);
        let temperature = tm * ratio;
        AtmosphereState {
            temperature_k: temperature,
            pressure_pa: pressure,
            density_kg_m3: density,
            speed_of_sound_m_s: (GAMMA * GAS_CONSTANT * tm / M0).sqrt(),
            dynamic_viscosity_pa_s: Some(sutherland_viscosity(temperature)),
            molar_mass_kg_mol: M0 * ratio * 1e-3,
        }
    }

    /// (density, speed of sound) at geometric altitude `z_m` in [-5 km, 86 km] (not checked
    /// here): the same values as [`LowerLayers::state`], without the other fields.
    #[inline]
    pub(crate) fn density_speed_of_sound(&self, z_m: f64) -> (f64, f64) {
        let (tm, pressure) = self.molecular_temperature_pressure(z_m);
        (
            pressure * M0 / (GAS_CONSTANT * tm),
            (GAMMA * GAS_CONSTANT * tm / M0).sqrt(),
        )
    }

    /// (molecular-scale temperature T_M, pressure) at geometric altitude `z_m` (eqs. 23, 33a,
    /// 33b).
    #[inline]
    fn molecular_temperature_pressure(&self, z_m: f64) -> (f64, f64) {
        let h = EARTH_RADIUS_M * z_m / (EARTH_RADIUS_M + z_m);
        // Branch-free layer index: the number of layer bases (above the first) at or below H.
        let b = usize::from(h >= self.base_h[1])
            + usize::from(h >= self.base_h[2])
            + usize::from(h >= self.base_h[3])
            + usize::from(h >= self.base_h[4])
            + usize::from(h >= self.base_h[5])
            + usize::from(h >= self.base_h[6]);
        let dh = h - self.base_h[b];
        let lapse = self.lapse[b];
        let tm = self.base_tm[b] + lapse * dh;
        let ln_p = if lapse == 0.0 {
            self.base_ln_p[b] - self.exponent[b] * dh
        } else {
            self.base_ln_p[b] + self.exponent[b] * (self.base_ln_tm[b] - tm.ln())
        };
        (tm, ln_p.exp())
    }
}

/// M/M0 at geometric altitude `z_m`: 1 below 80 km, table 8 linearly interpolated above.
#[inline]
fn molar_mass_ratio(z_m: f64) -> f64 {
    if z_m <= MOLAR_MASS_RATIO_START_M {
        return 1.0;
    }
    let u = (z_m - MOLAR_MASS_RATIO_START_M) / MOLAR_MASS_RATIO_STEP_M;
    let last = MOLAR_MASS_RATIO.len() - 2;
    // `u` is positive here; the cast truncates toward zero and is clamped to the last interval.
    let i = (u as usize).min(last);
    let t = u - i as f64;
    MOLAR_MASS_RATIO[i] + t * (MOLAR_MASS_RATIO[i + 1] - MOLAR_MASS_RATIO[i])
}

/// Sutherland's law μ = β·T^{3/2} / (T + S) [Pa·s] (eq. 51), with the standard's β and S.
#[inline]
pub fn sutherland_viscosity(temperature_k: f64) -> f64 {
    SUTHERLAND_BETA * temperature_k * temperature_k.sqrt() / (temperature_k + SUTHERLAND_S)
}
