//! The mechanical energy of two masses on an elastic line, from a run's trajectory columns.
//!
//! E = ½·m_b·v_b² + ½·m_c·v_c² + ½·k·x² + g·(m_b·h_b + m_c·h_c), x = max(0, ε)·L the line's
//! stretch (`line_strain` ε), v_b and v_c the body's and the canopy's speeds (`speed_m_s`,
//! `canopy_speed_m_s`; Earth-relative, i.e. inertial on a non-rotating Earth), h_b and h_c
//! their altitudes (`altitude_m`, `canopy_altitude_m`). Without drag and damping the lines
//! conserve E exactly (the tension is the gradient of ½kx², and does no net work otherwise);
//! gravity is taken as uniform, g·h in place of −μ/r, which differs by g·h²/R, i.e. by
//! 2.5e-5 × 25 m × 25/6.4e6 m: 2.4e-9 J on a 10 kg body, nothing. The value is the largest
//! |E(t) − E(t₀)| over the samples from t₀ (`from`) on, E(t₀) interpolated linearly in time.

use anyhow::{Context, Result, bail};
use edl_core::interpolation::{Extrapolation, interpolate};

use super::expr::eval;
use super::run::Run;
use super::schema::TwoMass;

/// The largest |E(t) − E(t0)| over the samples from t0 on \[J\] (module documentation).
pub fn energy_deviation(line: &TwoMass, g: f64, t0: f64, run: &Run) -> Result<f64> {
    let m_b = eval(&line.body_mass_kg, run)?;
    let m_c = eval(&line.canopy_mass_kg, run)?;
    let k = eval(&line.stiffness_n_m, run)?;
    let l = eval(&line.length_m, run)?;
    let ts = run.time()?;
    let cols = [
        run.column("speed_m_s")?,
        run.column("canopy_speed_m_s")?,
        run.column("line_strain")?,
        run.column("altitude_m")?,
        run.column("canopy_altitude_m")?,
    ];
    let energy = |i: usize| {
        let (vb, vc, strain, hb, hc) = (cols[0][i], cols[1][i], cols[2][i], cols[3][i], cols[4][i]);
        let x = strain.max(0.0) * l;
        0.5 * m_b * vb * vb + 0.5 * m_c * vc * vc + 0.5 * k * x * x + g * (m_b * hb + m_c * hc)
    };
    let e: Vec<f64> = (0..ts.len()).map(energy).collect();
    let e0 = interpolate(ts, &e, t0, Extrapolation::Clamp).context("interpolation")?;
    let mut worst: f64 = 0.0;
    let mut any = false;
    for (t, ei) in ts.iter().zip(&e) {
        if *t >= t0 {
            worst = worst.max((ei - e0).abs());
            any = true;
        }
    }
    if !any {
        bail!("no sample from t = {t0} s on");
    }
    Ok(worst)
}
