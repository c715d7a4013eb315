//! Signal processing of a trajectory column: the dominant frequency of an oscillation.
//!
//! The mean is taken over the window [a, b]; each upward crossing of the mean is located by
//! linear interpolation between the two samples around it; the frequency is (n − 1)/(t_n − t_1)
//! over the n crossings, the mean period's inverse. Fewer than two crossings (or fewer than
//! three samples in the window): no frequency.

/// Mean frequency of upward mean-crossings of `ys` in [a, b].
pub fn dominant_frequency(ts: &[f64], ys: &[f64], a: f64, b: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = ts
        .iter()
        .zip(ys)
        .filter(|(t, _)| **t >= a && **t <= b)
        .map(|(t, y)| (*t, *y))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let mean = pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64;
    let mut crossings = Vec::new();
    for w in pts.windows(2) {
        let (t0, y0) = (w[0].0, w[0].1 - mean);
        let (t1, y1) = (w[1].0, w[1].1 - mean);
        if y0 < 0.0 && y1 >= 0.0 && y1 != y0 {
            crossings.push(t0 + (t1 - t0) * (-y0) / (y1 - y0));
        }
    }
    if crossings.len() < 2 {
        return None;
    }
    let span = crossings[crossings.len() - 1] - crossings[0];
    (span > 0.0).then(|| (crossings.len() - 1) as f64 / span)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn frequency_of_a_sine() {
        let ts: Vec<f64> = (0..2000).map(|i| f64::from(i) * 0.1).collect();
        let ys: Vec<f64> = ts.iter().map(|t| (2.0 * PI * 0.04 * t).sin()).collect();
        let f = dominant_frequency(&ts, &ys, 0.0, 199.0).unwrap_or(f64::NAN);
        assert!((f - 0.04).abs() < 1e-3, "f = {f}");
    }
}
