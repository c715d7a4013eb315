//! The US Standard Atmosphere 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335), −5 km to 1000 km.
//!
//! [`Us76`] evaluates the standard at a geometric altitude:
//!
//! - **−5 km to 86 km**: the closed-form equations of the seven layers (see [`lower`]), each
//!   call evaluated directly (one logarithm and one exponential).
//! - **86 km to 1000 km**: the temperature segments of table 5 (evaluated directly) and the
//!   pressure and density that follow from the species number densities N2, O, O2, Ar, He and
//!   H, integrated from the standard's diffusion equations (see [`upper`]). The integration is
//!   done once per process, at first use (or at [`Us76::warm_up`]), onto a 0.25 km table of
//!   ln(N·T) and ln(ρ·T) (N the total number density) with exact slopes, interpolated by cubic Hermite polynomials
//!   (see [`table`]).
//!
//! **Interpolation error of the table**, measured against the direct integration
//! ([`Us76::state_direct`], steps of 0.05 km, itself converged to better than 1e-11) at the
//! quarter, half and three-quarter points of every table interval from 86 to 1000 km (the
//! test `table_matches_direct_integration`): at most 3.6e-8 relative in pressure and density,
//! just below 110 km where the elliptical temperature profile bends most sharply; at most
//! 1.2e-9 elsewhere below 150 km and 1.2e-11 above 150 km. Mean molar mass: 1e-9. Temperature
//! is evaluated directly, not interpolated. At the nodes the table equals the direct integration
//! to 1e-10.
//!
//! **Quantities the standard does not define above 86 km.** The standard tabulates the speed of
//! sound and the dynamic viscosity only up to 86 km, where the air is a continuum of constant
//! composition. Above 86 km [`AtmosphereState::dynamic_viscosity_pa_s`] is `None`, and the
//! speed of sound is given as (γ·P/ρ)^½ with γ = 1.4, i.e. (γ·R*·T/M)^½ with the local mean
//! molecular weight: the continuation that the simulators need for a Mach number, flagged here
//! as outside the standard.

pub mod constants;
pub mod lower;
pub mod table;
pub mod upper;

use std::sync::OnceLock;

use crate::{AtmosError, Atmosphere, AtmosphereState, OutOfRange};
use constants::{AVOGADRO_PER_KMOL, BOLTZMANN, GAMMA};
pub use lower::sutherland_viscosity;
pub use upper::SpeciesDensities;

/// Step of the direct integration used by [`Us76::state_direct`] \[km\].
pub const DIRECT_STEP_KM: f64 = 0.05;

static LOWER: OnceLock<lower::LowerLayers> = OnceLock::new();
static UPPER: OnceLock<table::UpperTable> = OnceLock::new();

fn lower_layers() -> &'static lower::LowerLayers {
    LOWER.get_or_init(lower::LowerLayers::new)
}

fn upper_table() -> &'static table::UpperTable {
    UPPER.get_or_init(table::UpperTable::build)
}

/// The US Standard Atmosphere 1976 from −5 km to 1000 km geometric altitude.
///
/// `Us76::new()` is free: the upper-atmosphere table is built once per process, at the first
/// evaluation above 86 km, and shared by every `Us76` value and thread (a few milliseconds;
/// call [`Us76::warm_up`] to take that cost at a moment of your choosing).
///
/// ```
/// use edl_atmos::{Atmosphere, OutOfRange, Us76};
///
/// let atmosphere = Us76::new();
/// let sea_level = atmosphere.state(0.0)?;
/// assert_eq!(sea_level.temperature_k, 288.15);
/// assert!((sea_level.pressure_pa - 101_325.0).abs() < 1e-6);
/// assert!((sea_level.density_kg_m3 - 1.225).abs() < 1e-4);
///
/// // Above 86 km: number-density integration; viscosity is not defined by the standard there.
/// let thermosphere = atmosphere.state(300_000.0)?;
/// assert!((thermosphere.pressure_pa / 8.7704e-6 - 1.0).abs() < 2e-3);
/// assert!(thermosphere.dynamic_viscosity_pa_s.is_none());
///
/// // Outside -5 km .. 1000 km: an error, unless the caller asks for clamping.
/// assert!(atmosphere.state(1.2e6).is_err());
/// let clamped = Us76::with_policy(OutOfRange::Clamp).state(1.2e6)?;
/// assert_eq!(clamped, atmosphere.state(1.0e6)?);
/// # Ok::<(), edl_atmos::AtmosError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Us76 {
    policy: OutOfRange,
}

impl Us76 {
    /// Lowest altitude of the standard's tables \[m\].
    pub const MIN_ALTITUDE_M: f64 = -5_000.0;
    /// Highest altitude of the standard \[m\].
    pub const MAX_ALTITUDE_M: f64 = 1_000_000.0;
    /// Where the upper atmosphere (number-density integration) begins \[m\].
    pub const UPPER_BASE_M: f64 = 86_000.0;

    /// The standard, with out-of-range altitudes reported as errors.
    pub fn new() -> Self {
        Us76 {
            policy: OutOfRange::Error,
        }
    }

    /// The standard with the given out-of-range policy.
    pub fn with_policy(policy: OutOfRange) -> Self {
        Us76 { policy }
    }

    /// The out-of-range policy.
    pub fn policy(&self) -> OutOfRange {
        self.policy
    }

    /// Builds the shared upper-atmosphere table now (otherwise built at first use).
    pub fn warm_up() {
        lower_layers();
        upper_table();
    }

    /// Applies the range check and the policy: the altitude to evaluate at.
    #[inline]
    fn checked_altitude(&self, altitude_m: f64) -> Result<f64, AtmosError> {
        if !altitude_m.is_finite() {
            return Err(AtmosError::NotFinite {
                quantity: "altitude_m",
                value: altitude_m,
            });
        }
        if (Self::MIN_ALTITUDE_M..=Self::MAX_ALTITUDE_M).contains(&altitude_m) {
            return Ok(altitude_m);
        }
        match self.policy {
            OutOfRange::Error => Err(AtmosError::OutOfRange { altitude_m }),
            OutOfRange::Clamp => Ok(altitude_m.clamp(Self::MIN_ALTITUDE_M, Self::MAX_ALTITUDE_M)),
        }
    }

    /// Like [`Atmosphere::state`], but above 86 km from a direct integration of the standard's
    /// equations up to this altitude instead of the table (steps of [`DIRECT_STEP_KM`]).
    /// Slow (milliseconds): for checks, not for simulations.
    pub fn state_direct(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        Ok(self.states_direct(&[altitude_m])?.remove(0))
    }

    /// [`Us76::state_direct`] for many altitudes at the cost of one integration.
    pub fn states_direct(&self, altitudes_m: &[f64]) -> Result<Vec<AtmosphereState>, AtmosError> {
        let checked: Vec<f64> = altitudes_m
            .iter()
            .map(|&a| self.checked_altitude(a))
            .collect::<Result<_, _>>()?;
        let densities = species_at(&checked);
        Ok(checked
            .iter()
            .zip(densities)
            .map(|(&z_m, s)| match s {
                None => lower_layers().state(z_m),
                Some(s) => {
                    let t = upper::temperature(z_m * 1e-3).0;
                    let (p, rho) = upper::pressure_density(&s, t);
                    upper_state(t, p, rho)
                }
            })
            .collect())
    }

    /// (density \[kg/m³\], speed of sound \[m/s\]) at `altitude_m`: the same values, bit
    /// for bit, and the same errors as [`Atmosphere::state`], without the other fields (for
    /// a simulation's right-hand side, which needs only these two).
    #[inline(always)]
    pub fn density_speed_of_sound(&self, altitude_m: f64) -> Result<(f64, f64), AtmosError> {
        let z_m = self.checked_altitude(altitude_m)?;
        if z_m <= Self::UPPER_BASE_M {
            Ok(lower_layers().density_speed_of_sound(z_m))
        } else {
            let z = z_m * 1e-3;
            let (ln_nt, ln_rho_t) = upper_table().eval(z);
            let t = upper::temperature(z).0;
            let (p, rho) = (ln_nt.exp() * BOLTZMANN, ln_rho_t.exp() / t);
            Ok((rho, (GAMMA * p / rho).sqrt()))
        }
    }

    /// Species number densities at an altitude from 86 km to 1000 km, by direct integration
    /// (slow). Below 86 km the standard does not compute species: the result is `None`.
    pub fn species_direct(&self, altitude_m: f64) -> Result<Option<SpeciesDensities>, AtmosError> {
        let z_m = self.checked_altitude(altitude_m)?;
        Ok(species_at(&[z_m]).remove(0))
    }
}

/// Directly integrated species at each altitude (None at or below 86 km).
fn species_at(altitudes_m: &[f64]) -> Vec<Option<SpeciesDensities>> {
    let mut order: Vec<usize> = (0..altitudes_m.len())
        .filter(|&i| altitudes_m[i] > Us76::UPPER_BASE_M)
        .collect();
    order.sort_by(|&a, &b| altitudes_m[a].total_cmp(&altitudes_m[b]));
    let targets: Vec<f64> = order.iter().map(|&i| altitudes_m[i] * 1e-3).collect();
    let mut out = vec![None; altitudes_m.len()];
    if targets.is_empty() {
        return out;
    }
    let (states, at_500) = upper::integrate(&targets, DIRECT_STEP_KM);
    for ((&i, &z), y) in order.iter().zip(targets.iter()).zip(states.iter()) {
        out[i] = Some(upper::species(z, y, &at_500, upper::Side::Above));
    }
    out
}

/// The state above 86 km from T, P, ρ.
#[inline]
fn upper_state(t: f64, p: f64, rho: f64) -> AtmosphereState {
    AtmosphereState {
        temperature_k: t,
        pressure_pa: p,
        density_kg_m3: rho,
        speed_of_sound_m_s: (GAMMA * p / rho).sqrt(),
        dynamic_viscosity_pa_s: None,
        // M = ρ·N_A / N with N = P / (k·T), converted from kg/kmol to kg/mol.
        molar_mass_kg_mol: rho * AVOGADRO_PER_KMOL * BOLTZMANN * t / p * 1e-3,
    }
}

impl Atmosphere for Us76 {
    #[inline]
    fn state(&self, altitude_m: f64) -> Result<AtmosphereState, AtmosError> {
        let z_m = self.checked_altitude(altitude_m)?;
        if z_m <= Self::UPPER_BASE_M {
            Ok(lower_layers().state(z_m))
        } else {
            let z = z_m * 1e-3;
            let (ln_nt, ln_rho_t) = upper_table().eval(z);
            let t = upper::temperature(z).0;
            Ok(upper_state(t, ln_nt.exp() * BOLTZMANN, ln_rho_t.exp() / t))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    /// Values of the standard's Table I (NOAA-S/T 76-1562, geometric altitude), as printed
    /// (5 significant figures): altitude \[km\], T \[K\], P \[Pa\], ρ [kg/m³].
    const TABLE_I: [(f64, f64, f64, f64); 9] = [
        (0.0, 288.150, 1.013_25e5, 1.225_0),
        (11.0, 216.774, 2.269_9e4, 3.648_0e-1),
        (20.0, 216.650, 5.529_3e3, 8.891_0e-2),
        (32.0, 228.490, 8.890_6e2, 1.355_5e-2),
        (47.0, 269.680, 1.158_5e2, 1.496_5e-3),
        (50.0, 270.650, 7.977_9e1, 1.026_9e-3),
        (80.0, 198.639, 1.052_4, 1.845_8e-5),
        (86.0, 186.870, 3.733_8e-1, 6.958_0e-6),
        (1000.0, 1000.0, 7.513_8e-9, 3.561e-15),
    ];

    #[test]
    fn published_table_i_values() {
        let us76 = Us76::new();
        for (z_km, t, p, rho) in TABLE_I {
            let s = us76.state(z_km * 1e3).unwrap_or_else(|e| panic!("{e}"));
            // Printed to 5 significant figures below 86 km; 0.2 % above (see the crate docs).
            let tol = if z_km < 86.0 { 1.2e-4 } else { 2e-3 };
            assert!(
                (s.temperature_k - t).abs() < 6e-3,
                "{z_km} km: T {} vs {t}",
                s.temperature_k
            );
            assert!(
                rel(s.pressure_pa, p) < tol,
                "{z_km} km: p {} vs {p}",
                s.pressure_pa
            );
            assert!(
                rel(s.density_kg_m3, rho) < tol,
                "{z_km} km: rho {} vs {rho}",
                s.density_kg_m3
            );
        }
    }

    /// The right-hand side's shortcut gives the state's density and speed of sound bit for
    /// bit, in every layer, in the upper table and at the boundaries, and the same errors.
    #[test]
    fn density_speed_of_sound_is_the_state_s() {
        let us76 = Us76::new();
        let mut z = -5_000.0;
        while z <= 1.0e6 {
            for h in [
                z,
                z + 0.37,
                86_000.0,
                79_999.99,
                80_000.0,
                84_852.0,
                11_000.0,
            ] {
                let s = us76.state(h).unwrap_or_else(|e| panic!("{e}"));
                let (rho, a) = us76
                    .density_speed_of_sound(h)
                    .unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(rho.to_bits(), s.density_kg_m3.to_bits(), "rho at {h} m");
                assert_eq!(a.to_bits(), s.speed_of_sound_m_s.to_bits(), "a at {h} m");
            }
            z += 997.0;
        }
        for h in [f64::NAN, 1.2e6, -5_001.0] {
            assert_eq!(
                us76.density_speed_of_sound(h).map_err(|e| e.to_string()),
                us76.state(h)
                    .map(|s| (s.density_kg_m3, s.speed_of_sound_m_s))
                    .map_err(|e| e.to_string())
            );
        }
        let clamped = Us76::with_policy(OutOfRange::Clamp);
        assert_eq!(
            clamped.density_speed_of_sound(1.2e6).ok(),
            clamped
                .state(1.0e6)
                .ok()
                .map(|s| (s.density_kg_m3, s.speed_of_sound_m_s))
        );
    }

    #[test]
    fn sea_level_exact() {
        let s = Us76::new().state(0.0).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.temperature_k, 288.15);
        assert!(rel(s.pressure_pa, 101_325.0) < 1e-14);
        // ρ0 = P0·M0/(R*·T0) = 1.2250 kg/m³; a0 = 340.294 m/s, μ0 = 1.7894e-5 Pa·s (Table I).
        assert!(rel(s.density_kg_m3, 1.225) < 1e-6);
        assert!((s.speed_of_sound_m_s - 340.294).abs() < 1e-3);
        let mu = s.dynamic_viscosity_pa_s.unwrap_or(f64::NAN);
        assert!(rel(mu, 1.7894e-5) < 5e-5, "{mu}");
        assert!(rel(s.molar_mass_kg_mol, 0.028_964_4) < 1e-15);
    }

    #[test]
    fn molar_mass_ratio_and_86_km() {
        let us76 = Us76::new();
        // Table 8: M/M0 = 0.999579 at 86 km, 0.999870 at 83 km; T = T_M·M/M0.
        let s86 = us76.state(86_000.0).unwrap_or_else(|e| panic!("{e}"));
        assert!(rel(s86.molar_mass_kg_mol, 0.028_964_4 * 0.999_579) < 1e-12);
        assert!((s86.temperature_k - 186.8673).abs() < 2e-4);
        let s83 = us76.state(83_000.0).unwrap_or_else(|e| panic!("{e}"));
        assert!(rel(s83.molar_mass_kg_mol, 0.028_964_4 * 0.999_870) < 1e-12);
        // Continuity across 86 km between the closed form and the number densities.
        let above = us76.state(86_000.001).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            rel(above.pressure_pa, s86.pressure_pa) < 2e-5,
            "{above:?} vs {s86:?}"
        );
        assert!(rel(above.density_kg_m3, s86.density_kg_m3) < 2e-5);
        assert!(rel(above.molar_mass_kg_mol, s86.molar_mass_kg_mol) < 1e-6);
        assert!(s86.dynamic_viscosity_pa_s.is_some());
        assert!(above.dynamic_viscosity_pa_s.is_none());
    }

    #[test]
    fn species_at_86_km_and_hydrogen_at_500_km() {
        let us76 = Us76::new();
        let s = us76
            .species_direct(86_000.001)
            .unwrap_or_else(|e| panic!("{e}"))
            .unwrap_or_else(|| panic!("above 86 km"));
        // Table 9.
        assert!(rel(s.n2, 1.129_794e20) < 1e-6);
        assert!(rel(s.o, 8.6e16) < 1e-5);
        assert!(s.h == 0.0);
        let h = us76
            .species_direct(500e3)
            .unwrap_or_else(|e| panic!("{e}"))
            .map_or(0.0, |s| s.h);
        assert!(rel(h, 8.0e10) < 1e-12, "{h}");
        assert!(
            us76.species_direct(50e3)
                .unwrap_or_else(|e| panic!("{e}"))
                .is_none()
        );
    }

    #[test]
    fn direct_integration_is_converged() {
        // Step 0.05 km (DIRECT_STEP_KM) against 0.0125 km: the order-8 method agrees to < 1e-11.
        let targets = [90.0, 100.0, 109.9, 150.0, 300.0, 1000.0];
        let (coarse, c500) = upper::integrate(&targets, DIRECT_STEP_KM);
        let (fine, f500) = upper::integrate(&targets, DIRECT_STEP_KM / 4.0);
        for ((z, a), b) in targets.iter().zip(&coarse).zip(&fine) {
            let sa = upper::species(*z, a, &c500, upper::Side::Above);
            let sb = upper::species(*z, b, &f500, upper::Side::Above);
            for (x, y) in sa.as_array().iter().zip(sb.as_array().iter()) {
                if *y > 0.0 {
                    assert!(rel(*x, *y) < 1e-11, "{z} km: {sa:?} vs {sb:?}");
                }
            }
        }
    }

    #[test]
    fn gauss_collocation_coefficients() {
        let g = upper::Gauss4::new();
        // Row sums of A are the nodes; the weights integrate t^k exactly up to k = 7.
        let (c, b, a) = g.parts();
        for k in 0..4 {
            assert!((a[k].iter().sum::<f64>() - c[k]).abs() < 1e-15);
        }
        for p in 0..8 {
            let quad: f64 = (0..4).map(|j| b[j] * c[j].powi(p)).sum();
            assert!((quad - 1.0 / f64::from(p + 1)).abs() < 1e-15, "degree {p}");
        }
    }

    #[test]
    fn out_of_range_and_nan() {
        let us76 = Us76::new();
        assert!(
            matches!(us76.state(-5_001.0), Err(AtmosError::OutOfRange { altitude_m }) if altitude_m == -5_001.0)
        );
        assert!(matches!(
            us76.state(1_000_000.5),
            Err(AtmosError::OutOfRange { .. })
        ));
        assert!(matches!(
            us76.state(f64::NAN),
            Err(AtmosError::NotFinite { .. })
        ));
        assert!(us76.state(-5_000.0).is_ok());
        assert!(us76.state(1_000_000.0).is_ok());
        let clamp = Us76::with_policy(OutOfRange::Clamp);
        assert_eq!(clamp.state(-7e3).ok(), us76.state(-5e3).ok());
        assert_eq!(clamp.state(2e6).ok(), us76.state(1e6).ok());
        assert!(matches!(
            clamp.state(f64::NAN),
            Err(AtmosError::NotFinite { .. })
        ));
        assert!(matches!(
            clamp.state(f64::INFINITY),
            Err(AtmosError::NotFinite { .. })
        ));
    }

    #[test]
    fn every_state_is_finite_and_positive() {
        let us76 = Us76::new();
        for i in 0..=10_050 {
            let z = -5_000.0 + f64::from(i) * 100.0;
            let s = us76.state(z).unwrap_or_else(|e| panic!("{e}"));
            for v in [
                s.temperature_k,
                s.pressure_pa,
                s.density_kg_m3,
                s.speed_of_sound_m_s,
                s.molar_mass_kg_mol,
            ] {
                assert!(v.is_finite() && v > 0.0, "{z} m: {s:?}");
            }
            assert_eq!(s.dynamic_viscosity_pa_s.is_some(), z <= 86_000.0);
        }
    }
}
