//! The logarithmic decrement of a sampled, damped oscillation (a trajectory column).
//!
//! In the window [a, b] (repeated times, such as an event's row beside an output row, are
//! dropped), every interior sample larger (smaller) than both neighbours is a local maximum
//! (minimum). Its value is refined by the parabola through the three samples; with evenly
//! spaced samples t ± h: y* = y₀ − (y₊ − y₋)²/(8·(y₊ − 2y₀ + y₋)), the vertex at
//! t₀ + h·(y₋ − y₊)/(2·(y₋ − 2y₀ + y₊)) (for a sinusoid of period P sampled at h, the value's
//! error is of order (2πh/P)⁴). Between successive extrema (alternately maxima and minima) the
//! peak-to-trough amplitudes P_i = |y*_{i+1} − y*_i| of a damped sinusoid about a constant
//! mean, y = ȳ + A·e^{−ζωt}·cos(ω_d t + φ), whose extrema are half a damped period apart,
//! decay by e^{−δ/2} each: ln P_i = ln P_0 − i·δ/2. The decrement is −2 × the least-squares
//! slope of ln P_i over i (every amplitude counted once, which also cancels, to first order,
//! the alternating effect of a slow drift of the mean). Fewer than three amplitudes: none.

/// The extrema (time, value) of `ys` over `ts` in [a, b], refined by parabolas.
pub fn extrema(ts: &[f64], ys: &[f64], a: f64, b: f64) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for (t, y) in ts.iter().zip(ys) {
        if *t < a || *t > b {
            continue;
        }
        match pts.last() {
            Some(last) if *t <= last.0 => {}
            _ => pts.push((*t, *y)),
        }
    }
    let mut out = Vec::new();
    for w in pts.windows(3) {
        let ((t0, y0), (t1, y1), (t2, y2)) = (w[0], w[1], w[2]);
        let is_max = y1 > y0 && y1 > y2;
        let is_min = y1 < y0 && y1 < y2;
        if !(is_max || is_min) {
            continue;
        }
        // The parabola through three (not necessarily even) points, in Newton form.
        let d01 = (y1 - y0) / (t1 - t0);
        let d12 = (y2 - y1) / (t2 - t1);
        let c2 = (d12 - d01) / (t2 - t0);
        if c2 == 0.0 {
            out.push((t1, y1));
            continue;
        }
        // y = y0 + d01 (t − t0) + c2 (t − t0)(t − t1); y' = 0 at:
        let tv = 0.5 * (t0 + t1) - d01 / (2.0 * c2);
        let yv = y0 + d01 * (tv - t0) + c2 * (tv - t0) * (tv - t1);
        out.push((tv, yv));
    }
    out
}

/// The logarithmic decrement of the oscillation of `ys` in [a, b] (module documentation).
pub fn log_decrement(ts: &[f64], ys: &[f64], a: f64, b: f64) -> Option<f64> {
    let ext = extrema(ts, ys, a, b);
    let amplitudes: Vec<f64> = ext.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
    if amplitudes.len() < 3 || amplitudes.iter().any(|p| p.is_nan() || *p <= 0.0) {
        return None;
    }
    let n = amplitudes.len() as f64;
    let logs: Vec<f64> = amplitudes.iter().map(|p| p.ln()).collect();
    let i_mean = (n - 1.0) / 2.0;
    let l_mean = logs.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, l) in logs.iter().enumerate() {
        let di = i as f64 - i_mean;
        sxy += di * (l - l_mean);
        sxx += di * di;
    }
    Some(-2.0 * sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A damped cosine about a mean, sampled at 1/200 of its period: the decrement of its
    /// damping ratio to 1e-6.
    #[test]
    fn decrement_of_a_damped_cosine() {
        let zeta: f64 = 0.05;
        let omega = 2.0 * PI * 10.0;
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let ts: Vec<f64> = (0..=10_000).map(|i| f64::from(i) * 5e-4).collect();
        let ys: Vec<f64> = ts
            .iter()
            .map(|t| 3.0 + 2.0 * (-zeta * omega * t).exp() * (wd * t + 0.3).cos())
            .collect();
        let d = log_decrement(&ts, &ys, 0.0, 0.8).unwrap_or(f64::NAN);
        let exact = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
        assert!((d / exact - 1.0).abs() < 1e-6, "{d} against {exact}");
    }

    /// Repeated times are dropped; a monotonic signal has no decrement.
    #[test]
    fn repeated_times_and_no_oscillation() {
        let ts = [0.0, 1.0, 1.0, 2.0, 3.0];
        let ys = [0.0, 1.0, 1.0, 2.0, 3.0];
        assert!(extrema(&ts, &ys, 0.0, 3.0).is_empty());
        assert!(log_decrement(&ts, &ys, 0.0, 3.0).is_none());
    }
}
