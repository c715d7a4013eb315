//! Closed-form references computed from a case's own inputs.
//!
//! - Kepler: drag-free flight from a horizontal start (apoapsis) at r₀ = R + h with speed v₀,
//!   on the conic p = (r₀v₀)²/μ, e = 1 − p/r₀, r(ν) = p/(1 + e cos ν), to the first ν in
//!   (π, 2π) with r = R: range R(ν − π), impact speed from vis-viva v² = μ(2/R − 1/a), flight
//!   time from Kepler's equation M = E − e sin E, t = (M − π)/n with n = √(μ/a³).
//! - Tanh drop: a vertical drop from rest in constant density and gravity, v(t) = v_t tanh(g t /
//!   v_t), landing after t = v_t/g · arcosh(exp(h g / v_t²)).
//! - Terminal speed: v_t = √(2 m g / (ρ C_D S)).
//! - Two masses on an elastic line: the snatch ΔV·√(kμ) after (π/2)·√(μ/k), the logarithmic
//!   decrement 2πζ/√(1 − ζ²) ([`super::two_mass`]).

use std::f64::consts::PI;

use anyhow::{Result, bail};

use super::expr::eval;
use super::run::Run;
use super::schema::{ClosedForm, DropOutput, KeplerOutput};
use super::two_mass::{log_decrement, snatch_of};

/// Kepler: from apoapsis (horizontal start) at r0 with speed v0, to r = R.
fn kepler(h: f64, v0: f64, radius: f64, mu: f64, output: KeplerOutput) -> Result<f64> {
    let r0 = radius + h;
    let p = (r0 * v0).powi(2) / mu; // semi-latus rectum
    let e = 1.0 - p / r0; // r0 = p / (1 − e) at apoapsis
    if !(0.0..1.0).contains(&e) || e == 0.0 {
        bail!("Kepler closed form needs a start at apoapsis of an ellipse (e = {e})");
    }
    let cos_nu = (p / radius - 1.0) / e;
    if cos_nu.abs() > 1.0 {
        bail!("the orbit does not reach the surface");
    }
    // From ν = π (apoapsis) onward to the first ν with r = R, in (π, 2π).
    let nu_impact = 2.0 * PI - cos_nu.acos();
    match output {
        KeplerOutput::Range => Ok(radius * (nu_impact - PI)),
        KeplerOutput::ImpactSpeed => {
            let a = p / (1.0 - e * e);
            Ok((mu * (2.0 / radius - 1.0 / a)).sqrt())
        }
        KeplerOutput::FlightTime => {
            let a = p / (1.0 - e * e);
            let n = (mu / a.powi(3)).sqrt();
            // Eccentric anomaly in (π, 2π) for ν in (π, 2π).
            let half = ((1.0 - e) / (1.0 + e)).sqrt() * (nu_impact / 2.0).tan();
            let mut big_e = 2.0 * half.atan();
            if big_e < 0.0 {
                big_e += 2.0 * PI;
            }
            let m_impact = big_e - e * big_e.sin();
            let m_apo = PI; // E = π at apoapsis
            Ok((m_impact - m_apo) / n)
        }
    }
}

/// The closed form `c` for the run `run` at time `t` (NaN where the form has no time).
pub fn closed_at(c: &ClosedForm, run: &Run, t: f64) -> Result<f64> {
    match c {
        ClosedForm::Kepler {
            altitude_m,
            speed_m_s,
            radius_m,
            mu_m3_s2,
            output,
        } => kepler(
            eval(altitude_m, run)?,
            eval(speed_m_s, run)?,
            eval(radius_m, run)?,
            eval(mu_m3_s2, run)?,
            *output,
        ),
        ClosedForm::TanhDrop {
            terminal_speed_m_s,
            g_m_s2,
            height_m,
            output,
        } => {
            let vt = eval(terminal_speed_m_s, run)?;
            let g = eval(g_m_s2, run)?;
            let h = eval(height_m, run)?;
            let t_land = vt / g * (h * g / (vt * vt)).exp().acosh();
            Ok(match output {
                DropOutput::SpeedAtTime => vt * (g * t / vt).tanh(),
                DropOutput::LandingTime => t_land,
                DropOutput::LandingSpeed => vt * (g * t_land / vt).tanh(),
            })
        }
        ClosedForm::TerminalSpeed {
            mass_kg,
            g_m_s2,
            density_kg_m3,
            drag_area_m2,
        } => {
            let m = eval(mass_kg, run)?;
            let g = eval(g_m_s2, run)?;
            let rho = eval(density_kg_m3, run)?;
            let cds = eval(drag_area_m2, run)?;
            Ok((2.0 * m * g / (rho * cds)).sqrt())
        }
        ClosedForm::Snatch {
            relative_speed_m_s,
            line,
            output,
        } => snatch_of(eval(relative_speed_m_s, run)?, line, run, *output),
        ClosedForm::LogDecrement { damping_ratio } => log_decrement(eval(damping_ratio, run)?),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kepler_circular_limit_and_consistency() {
        // Nearly circular orbit at 100 km: the flight to the surface takes a long way round.
        let mu = 3.986004418e14;
        let r = 6_371_000.0;
        // Energy check: impact speed from vis-viva equals energy conservation.
        let h = 71_860.0;
        let v0 = 7390.0;
        let vi = kepler(h, v0, r, mu, KeplerOutput::ImpactSpeed).unwrap_or(f64::NAN);
        let e0 = 0.5 * v0 * v0 - mu / (r + h);
        let e1 = 0.5 * vi * vi - mu / r;
        assert!((e0 - e1).abs() < 1e-6 * e0.abs());
        let t = kepler(h, v0, r, mu, KeplerOutput::FlightTime).unwrap_or(f64::NAN);
        let range = kepler(h, v0, r, mu, KeplerOutput::Range).unwrap_or(f64::NAN);
        // Flat-Earth estimate: t ≈ sqrt(2h/g_eff) with g_eff = g − v²/r is of the same order.
        assert!(t > 100.0 && t < 2000.0, "t = {t}");
        assert!(
            range > 0.9 * v0 * t * r / (r + h) && range < 1.1 * v0 * t,
            "range = {range}"
        );
    }

    /// The DRAMA state's drag-free flight: 359.1499 s and 2644.313 km (independent evaluation
    /// of the same closed form in double precision).
    #[test]
    fn kepler_from_the_drama_state() {
        let mu = 3.986004418e14;
        let t =
            kepler(71_860.0, 7390.0, 6_371_000.0, mu, KeplerOutput::FlightTime).unwrap_or(f64::NAN);
        let s = kepler(71_860.0, 7390.0, 6_371_000.0, mu, KeplerOutput::Range).unwrap_or(f64::NAN);
        assert!((t - 359.149_938_5).abs() < 1e-6, "t = {t}");
        assert!((s - 2_644_312.938).abs() < 1e-2, "s = {s}");
    }
}
