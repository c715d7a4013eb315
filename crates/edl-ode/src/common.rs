//! Arithmetic shared by the methods: the first step (given, or Hairer's estimate), the search for a
//! non-finite component, and the latency helpers of the explicit Runge–Kutta step loops. The
//! step skeleton around it (set-up, budget, events, result) is in `skeleton`.

use nalgebra::SVector;

use crate::OdeSystem;
use crate::options::Options;
use crate::stats::Stats;

/// Hairer's unit roundoff `UROUND` (DOPRI5, DOP853).
pub(crate) const UROUND: f64 = 2.3e-16;

/// The first step, signed by `dir`: `options.h_initial` bounded by `h_max` where given, else
/// Hairer's initial step size estimate `HINIT` of order `iord` (DOPRI5/DOP853; Hairer, Nørsett
/// & Wanner, Solving ODEs I, section II.4):
///
/// 1. `d0 = ‖y0‖`, `d1 = ‖f0‖` in the weighted norm with `sk = atol + rtol·|y0|`;
///    `h0 = 0.01·d0/d1` (`1e-6` if either is below `1e-5`), bounded by `h_max`;
/// 2. one explicit Euler step `y1 = y0 + h0·f0`, `d2 = ‖f(t0 + h0, y1) − f0‖ / h0`;
/// 3. `h1 = (0.01 / max(d1, d2))^(1/iord)` (or `max(1e-6, 1e-3·h0)` if that maximum is below
///    1e-15), and `h = min(100·h0, h1, h_max)`.
///
/// `h_max` is positive; the result carries the sign `dir`. The estimate costs one RHS
/// evaluation, counted in `stats`; a given `h_initial` costs none.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<const N: usize, S: OdeSystem<N>>(
    system: &S,
    opt: &Options<N>,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    dir: f64,
    iord: i32,
    h_max: f64,
    stats: &mut Stats,
) -> f64 {
    if let Some(h) = opt.h_initial {
        return h.abs().min(h_max) * dir;
    }
    stats.rhs_evaluations += 1;
    let tol = &opt.tolerances;
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        let sk = tol.atol[i] + tol.rtol[i] * y[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (y[i] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1.0e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max) * dir;
    let y1 = y + f0 * h;
    let f1 = system.rhs(t + h, &y1);
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = tol.atol[i] + tol.rtol[i] * y[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        1.0e-6_f64.max(h.abs() * 1.0e-3)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(iord))
    };
    let h = (100.0 * h.abs()).min(h1).min(h_max);
    // A non-finite f1 makes h NaN: fall back to a tiny step, the first step then reports the
    // non-finite derivative with its component.
    if h.is_finite() && h > 0.0 {
        h * dir
    } else {
        1.0e-6_f64.min(h_max) * dir
    }
}

/// The first non-finite component among the given vectors, in order.
pub(crate) fn find_non_finite<const N: usize>(vs: &[&SVector<f64, N>]) -> usize {
    for v in vs {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return i;
        }
    }
    0
}

// ------------------------------------------------------------------------------------------
// Latency helpers of the explicit Runge–Kutta step loops.
//
// At the tolerances of interest a Dopri5/Dop853 step is bound by latency, not by throughput:
// every stage waits for the previous right-hand side, and the next step's first stage waits
// for the new step size, which waits for the error norm of the last stage. Whatever lies on
// that chain (k_last → error norm → step factor → h → first stage of the next step) costs its
// full latency once per step; everything else overlaps with the right-hand sides. The helpers
// below keep the chain short without changing what is computed.
// ------------------------------------------------------------------------------------------

/// `t_end − t`: the last step, stretched or cut to end exactly at `t_end`.
///
/// Cold and never inlined on purpose: a call cannot be if-converted, so the test "does
/// `t + 1.01 h` pass `t_end`?" at the top of every step compiles to a branch (predicted
/// "no" in every step but the last) instead of a branch-free select, which would add the
/// latency of the test (about 20 cycles) to the step size on the critical path of every step.
#[cold]
#[inline(never)]
pub(crate) fn step_to_end(t: f64, t_end: f64) -> f64 {
    t_end - t
}

/// `dir · h_max`: the new step size bounded by `h_max`. Never inlined for the same reason as
/// [`step_to_end`]: the test `|h_new| > h_max` stays a predicted branch, not a select on the
/// critical path.
#[inline(never)]
pub(crate) fn bounded_by_h_max(dir: f64, h_max: f64) -> f64 {
    dir * h_max
}

/// The new step size `h · clamp(f, lo, hi)` (`0 < lo < hi`) from `hf = h · f`, the factor
/// formed with `h` already in its scale (one multiplication less between the error norm and the
/// next step): `hf` itself when it lies strictly between `h · lo` and `h · hi`, else
/// `h · clamp_by_compare(hf / h, lo, hi)`, that is `h · lo` or `h · hi` (a NaN gives `h · lo`),
/// for either sign of `h`. The factor is almost always inside its bounds: the test is a branch,
/// predicted "inside", so that the step size does not wait for two selects (about 8 cycles) in
/// every step; the clamping itself is a cold call, which also keeps the compiler from turning
/// the test back into selects.
#[inline(always)]
pub(crate) fn clamped_step(h: f64, hf: f64, lo: f64, hi: f64) -> f64 {
    if (hf - h * lo) * (hf - h * hi) < 0.0 {
        hf
    } else {
        clamped_step_outside(h, hf, lo, hi)
    }
}

/// The rare case of [`clamped_step`].
#[cold]
#[inline(never)]
fn clamped_step_outside(h: f64, hf: f64, lo: f64, hi: f64) -> f64 {
    h * clamp_by_compare(hf / h, lo, hi)
}

/// `x` clamped to `[lo, hi]` by two comparisons, which compile to one `maxsd` and one `minsd`
/// (`f64::max`/`f64::min` add a NaN fix-up to each). Equal to `hi.min(lo.max(x))` for every
/// non-NaN `x`; a NaN gives `lo`.
#[inline(always)]
pub(crate) fn clamp_by_compare(x: f64, lo: f64, hi: f64) -> f64 {
    let x = if x > lo { x } else { lo };
    if x < hi { x } else { hi }
}

/// `Σ v_i²` in four interleaved partial sums, added pairwise at the end: the same terms as a
/// left-to-right sum with a shorter dependency chain (for N = 4: one square and two additions
/// instead of one square and four additions). The partial sums start at −0.0, the neutral
/// element of floating-point addition, so that the compiler drops the first addition.
#[inline(always)]
pub(crate) fn sum_of_squares<const N: usize>(v: &SVector<f64, N>) -> f64 {
    let mut s = [-0.0_f64; 4];
    for (i, x) in v.iter().enumerate() {
        s[i % 4] += x * x;
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

/// `max(a, b)` by one comparison (one `maxsd`): equal to `a.max(b)` unless `b` is NaN, when it
/// gives NaN (which the error norm then reports as non-finite) instead of `a`.
#[inline(always)]
pub(crate) fn max_by_compare(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamped_step_inside_outside_nan_and_backward() {
        for h in [0.5, -0.5] {
            assert_eq!(clamped_step(h, h * 2.0, 0.2, 10.0), h * 2.0);
            assert_eq!(clamped_step(h, h * 0.1, 0.2, 10.0), h * 0.2);
            assert_eq!(clamped_step(h, h * 50.0, 0.2, 10.0), h * 10.0);
            assert_eq!(clamped_step(h, f64::NAN, 0.2, 10.0), h * 0.2);
            assert_eq!(clamped_step(h, f64::INFINITY * h, 0.2, 10.0), h * 10.0);
        }
    }

    #[test]
    fn sum_of_squares_matches_the_plain_sum() {
        let v = SVector::<f64, 5>::new(1.0, -2.0, 3.0, 0.5, -0.25);
        assert_eq!(sum_of_squares(&v), 14.3125);
        assert_eq!(sum_of_squares(&SVector::<f64, 3>::zeros()), 0.0);
    }
}
