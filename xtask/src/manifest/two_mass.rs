//! Closed forms of two masses joined by a linear, tension-only line: the snatch of a stage on
//! elastic lines (edl-parsim's `deployment` module) and the decay of its axial oscillation.
//!
//! With m_b and m_c the body-end and canopy-end masses, k the line's stiffness and
//! μ = m_c·m_b/(m_c + m_b) the reduced mass, the stretch x = d − L of the line obeys
//! μ·ẍ + c·ẋ + k·x = F (F the difference of the external accelerations times μ), ω = √(k/μ).
//!
//! - **Snatch** (no drag, no gravity, no damping: F = 0, c = 0): the masses meet line stretch
//!   (x = 0) at the relative speed ẋ = ΔV, so x(t) = (ΔV/ω)·sin ωt while the line is taut. The
//!   tension T = k·x peaks a quarter period after line stretch, T_max = k·ΔV/ω = ΔV·√(k·μ) at
//!   t = π/(2ω) = (π/2)·√(μ/k), and the line goes slack at t = π/ω with ẋ = −ΔV: the masses
//!   part at ΔV again (the energy ½μΔV² is conserved through the snatch).
//! - **Logarithmic decrement** (c = 2ζ√(kμ), a steady F): x − F/k ∝ e^{−ζωt}·cos(ω_d·t + φ),
//!   ω_d = ω√(1 − ζ²); extrema of the same sign, a damped period 2π/ω_d apart, decay by
//!   e^{−δ} with δ = ζω·2π/ω_d = 2πζ/√(1 − ζ²) (W. T. Thomson and M. D. Dahleh, *Theory of
//!   Vibration with Applications*, 5th ed., Prentice Hall 1998, section 2.6). The tension
//!   k·x + c·ẋ of the Kelvin–Voigt line is a combination of x and ẋ, and decays alike.

use std::f64::consts::PI;

use anyhow::{Result, bail};

use super::expr::eval;
use super::run::Run;
use super::schema::{SnatchOutput, TwoMass};

/// The reduced mass μ and the stiffness k of a two-mass line.
fn reduced_mass_and_stiffness(line: &TwoMass, run: &Run) -> Result<(f64, f64)> {
    let m_b = eval(&line.body_mass_kg, run)?;
    let m_c = eval(&line.canopy_mass_kg, run)?;
    let k = eval(&line.stiffness_n_m, run)?;
    if [m_b, m_c, k].iter().any(|v| v.is_nan() || *v <= 0.0) {
        bail!("two masses on a line need m_b, m_c, k > 0 (got {m_b}, {m_c}, {k})");
    }
    Ok((m_c * m_b / (m_c + m_b), k))
}

/// The snatch closed form: peak tension ΔV·√(kμ) or its time after line stretch (π/2)·√(μ/k).
pub fn snatch(dv: f64, mu: f64, k: f64, output: SnatchOutput) -> f64 {
    match output {
        SnatchOutput::PeakTension => dv * (k * mu).sqrt(),
        SnatchOutput::TimeToPeak => 0.5 * PI * (mu / k).sqrt(),
    }
}

/// The snatch closed form of the line `line` of the run.
pub fn snatch_of(dv: f64, line: &TwoMass, run: &Run, output: SnatchOutput) -> Result<f64> {
    let (mu, k) = reduced_mass_and_stiffness(line, run)?;
    Ok(snatch(dv, mu, k, output))
}

/// δ = 2πζ/√(1 − ζ²), for 0 ≤ ζ < 1.
pub fn log_decrement(zeta: f64) -> Result<f64> {
    if !(0.0..1.0).contains(&zeta) {
        bail!("the logarithmic decrement needs 0 <= zeta < 1 (got {zeta})");
    }
    Ok(2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// μ = 0.9 kg, k = 1e4 N/m, ΔV = 20 m/s: 20·√9000 = 1897.367 N after π/2/105.409 s.
    #[test]
    fn snatch_of_the_validation_case() {
        let t = snatch(20.0, 0.9, 1e4, SnatchOutput::PeakTension);
        assert!((t - 1_897.366_596_101_027_5).abs() < 1e-9, "{t}");
        let tp = snatch(20.0, 0.9, 1e4, SnatchOutput::TimeToPeak);
        assert!((tp - 0.014_901_882_398_694_15).abs() < 1e-15, "{tp}");
    }

    /// Small damping: δ ≈ 2πζ; ζ = 0.05: 0.314 552 7.
    #[test]
    fn decrement_of_light_damping() {
        let d = log_decrement(0.05).unwrap_or(f64::NAN);
        assert!((d - 0.314_552_702_288_800_2).abs() < 1e-12, "{d}");
        assert!(log_decrement(1.0).is_err());
    }
}
