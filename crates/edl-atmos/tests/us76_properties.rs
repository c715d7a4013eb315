//! Properties of [`Us76`] over its whole range (proptest).
//!
//! - **Continuity at the layer boundaries**: at every boundary of the standard (the bases of the
//!   seven layers below 86 km, given in geopotential height `H` and met at the geometric
//!   altitude `Z = r₀ H / (r₀ − H)`, `r₀` = 6 356.766 km; the start of the molar-mass ratio
//!   table at 80 km; the joins of the temperature segments at 86, 91, 110 and 120 km, where the
//!   closed forms give way to the integrated table at 86 km) temperature, pressure and density
//!   at `Z − δ` and `Z + δ`, `δ ∈ (0, 1 mm]`, differ by less than 1e-6 relative. Within 2 mm the
//!   smooth change is at most `2 mm / H_p` in pressure and density (pressure scale height
//!   `H_p ≥ 5.9 km`: 3.4e-7) and `2 mm · |dT/dz| / T` in temperature (at most 12 K/km at 240 K:
//!   1e-7); a jump of the model at a boundary shows above that. One exception, the standard's
//!   own: at 86 km, where the pressure and density of the lower layers (hydrostatic from sea
//!   level) meet those of the number densities the standard gives for 86 km (table 9, which
//!   does not reproduce the hydrostatic values to all digits), pressure and density jump by
//!   1.08e-5: the bound there is 2e-5. And at 110 km the ellipse of 91-110 km (its constants
//!   `T_c`, `A`, `a` rounded to seven digits) ends at 239.99973 K instead of 240 K, a jump of
//!   1.14e-6 in T and so in `P = n k T`: the bound for T and P there is 2e-6.
//! - **Monotonic pressure**: `P(z + dz) < P(z)` for `z ∈ [0, 1000 km − dz]`, `dz ∈ [1 cm,
//!   1 km]` (the hydrostatic equation with ρ > 0; above 86 km through the cubic Hermite table,
//!   where monotonicity is not automatic).
//! - **Positive density, temperature in the table's range**: `ρ > 0` and
//!   `186.8673 K ≤ T ≤ 1000 K` (the isothermal 86-91 km layer `T7` and the exospheric `T∞`:
//!   the extremes of the standard over 0-1000 km) at every altitude.
//!
//! 256 cases per property (set below), well under a second in release.

use edl_atmos::us76::constants::{
    EARTH_RADIUS_M, LAYER_BASE_GEOPOTENTIAL_M, MOLAR_MASS_RATIO_START_M, T_INF, T7, Z7_KM, Z8_KM,
    Z9_KM, Z10_KM,
};
use edl_atmos::{Atmosphere, AtmosphereState, Us76};
use proptest::prelude::*;

/// Every boundary of the standard in 0-1000 km, as a geometric altitude \[m\].
fn boundaries_m() -> Vec<f64> {
    let mut z: Vec<f64> = LAYER_BASE_GEOPOTENTIAL_M[1..]
        .iter()
        .map(|h| EARTH_RADIUS_M * h / (EARTH_RADIUS_M - h))
        .collect();
    z.push(MOLAR_MASS_RATIO_START_M);
    z.extend([Z7_KM, Z8_KM, Z9_KM, Z10_KM].map(|km| km * 1e3));
    z
}

fn state(z: f64) -> AtmosphereState {
    Us76::new().state(z).expect("0-1000 km is in range")
}

fn relative_jump(a: f64, b: f64) -> f64 {
    (b / a - 1.0).abs()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn continuous_across_every_layer_boundary(
        index in 0..boundaries_m().len(),
        delta in 1e-6..1e-3_f64,
    ) {
        let z = boundaries_m()[index];
        let (below, above) = (state(z - delta), state(z + delta));
        for (name, a, b) in [
            ("T", below.temperature_k, above.temperature_k),
            ("P", below.pressure_pa, above.pressure_pa),
            ("rho", below.density_kg_m3, above.density_kg_m3),
        ] {
            let bound = if (z - Z7_KM * 1e3).abs() < 1.0 && name != "T" {
                2e-5
            } else if z == Z9_KM * 1e3 && name != "rho" {
                2e-6
            } else {
                1e-6
            };
            let jump = relative_jump(a, b);
            prop_assert!(jump < bound, "{name} at {z} m ± {delta} m: {a} -> {b} ({jump:e})");
        }
    }

    #[test]
    fn pressure_strictly_decreases_with_altitude(z in 0.0..1.0e6_f64, dz in 0.01..1000.0_f64) {
        let z = z.min(1.0e6 - dz);
        let (p0, p1) = (state(z).pressure_pa, state(z + dz).pressure_pa);
        prop_assert!(p1 < p0, "P({}) = {p1} not below P({z}) = {p0}", z + dz);
    }

    #[test]
    fn density_positive_and_temperature_within_the_standard(z in 0.0..=1.0e6_f64) {
        let s = state(z);
        prop_assert!(s.density_kg_m3 > 0.0 && s.density_kg_m3.is_finite(), "{s:?} at {z}");
        prop_assert!(
            (T7..=T_INF).contains(&s.temperature_k),
            "T = {} K at {z} m outside [{T7}, {T_INF}]",
            s.temperature_k
        );
    }
}

/// The boundaries themselves, once: the list holds the twelve joins (a test of the test).
#[test]
fn boundary_list_is_complete() {
    let z = boundaries_m();
    assert_eq!(z.len(), 12);
    // Z of H = 84.852 km' is 86 km (the standard's definition of the top of the lower part).
    assert!((z[6] - 86_000.0).abs() < 1.0, "{}", z[6]);
}
