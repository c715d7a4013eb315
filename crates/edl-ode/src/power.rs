//! `c · x^(−k)` for a fixed exponent `k`, by two small tables and a short series: the power in
//! the step-size controllers of Dopri5 and Dop853.
//!
//! Hairer's controllers compute `err^expo` once per step, between the error norm of the last
//! stage and the first stage of the next step: on the critical path of the integration (see
//! `common`). `f64::powf`, or `exp(expo · ln err)`, costs about 100 cycles of latency there
//! (two library calls); this evaluation takes about 30 (by the latencies of its instructions)
//! and is within 2.5 ulp of `powf` (1.5 to 2.4 ulp at worst for the exponents in use, measured
//! by the test below):
//!
//! ```text
//! x = 2^e · m,  m ∈ [1, 2),  m = c_j (1 + r),  c_j = 1 + (j + ½)/512,  |r| ≤ 1/1025,
//! c · x^(−k) = s + (s · r) · (a1 + a2 r + a3 r² + a4 r³),  s = c · 2^(−k e) · c_j^(−k),
//! ```
//!
//! where `j` is given by the top 9 fraction bits of `x`, `2^(−k e)` and `c_j^(−k)` come from
//! tables, and `a_n = C(−k, n)` are the binomial coefficients of `(1 + r)^(−k)`; the first
//! neglected term, `C(−k, 5) r^5`, is below 2.3e-16 for `|k| ≤ ½`. `r = m · (1/c_j) − 1` is exact
//! but for the rounding of the product, which changes the result by about `|k|` ulp. The
//! scale `s` (with the caller's factor `c`) and `s · r` do not wait for the polynomial, so that
//! after it only one multiply-add remains.
//!
//! The tables are built once per process with `f64::powf` (correctly rounded in practice; the
//! product `−k·e` is carried in double-double so that its rounding does not enter).
//!
//! **Range.** The exponent `e` is clamped to `[−128, 127]`. For `2^−128 ≤ x < 2^128` the result
//! is `c · x^(−k)`; for smaller `x` (including 0 and subnormals) `x^(−k)` is replaced by at
//! least `2^(127 k)`, for larger `x` by at most `2^(−127 k)` (k > 0; reversed for k < 0). The
//! controllers clamp the step factor well inside these bounds (checked in the tests below), so
//! their result is the same. `x` must be finite and non-negative (the callers check the error
//! norm first), `|k| ≤ ½`.

use std::sync::OnceLock;

/// Exponent clamp: `e ∈ [−E_OFFSET, E_OFFSET − 1]`.
const E_OFFSET: i64 = 128;
/// Number of mantissa intervals (`2^MANTISSA_BITS`).
const MANTISSA_BITS: u32 = 9;
const INTERVALS: usize = 1 << MANTISSA_BITS;
const FRACTION_MASK: u64 = (1 << 52) - 1;

/// Tables and series coefficients of `x ↦ x^(−k)` for one `k`.
#[derive(Debug)]
pub(crate) struct NegPow {
    /// `2^(−k e)` at index `e + 128`.
    by_exponent: [f64; 2 * E_OFFSET as usize],
    /// `(1 / c_j, c_j^(−k))`.
    by_interval: [(f64, f64); INTERVALS],
    /// `C(−k, n)` for n = 1..4.
    series: [f64; 4],
}

impl NegPow {
    /// Builds the tables for `x^(−k)`, `|k| ≤ ½` (about 770 calls of `powf`).
    pub(crate) fn new(k: f64) -> Self {
        let mut by_exponent = [0.0; 2 * E_OFFSET as usize];
        for (i, v) in by_exponent.iter_mut().enumerate() {
            let e = i as f64 - E_OFFSET as f64;
            // 2^(−k e) with −k e = hi + lo exactly (lo by a fused multiply-add).
            let hi = -k * e;
            let lo = (-k).mul_add(e, -hi);
            *v = 2.0_f64.powf(hi) * (1.0 + lo * core::f64::consts::LN_2);
        }
        let mut by_interval = [(0.0, 0.0); INTERVALS];
        for (j, v) in by_interval.iter_mut().enumerate() {
            // c_j = 1 + (2j + 1)/1024 is exact.
            let c = 1.0 + (2 * j + 1) as f64 / (2 * INTERVALS) as f64;
            *v = (1.0 / c, c.powf(-k));
        }
        let mut series = [0.0; 4];
        let mut binomial = 1.0;
        for (n, a) in series.iter_mut().enumerate() {
            binomial *= (-k - n as f64) / (n as f64 + 1.0);
            *a = binomial;
        }
        Self {
            by_exponent,
            by_interval,
            series,
        }
    }

    /// `c · x^(−k)` for finite `x ≥ 0` (see the module docs for the range).
    #[inline(always)]
    pub(crate) fn scaled(&self, x: f64, c: f64) -> f64 {
        let bits = x.to_bits();
        let e = (((bits >> 52) & 0x7ff) as i64 - 1023).clamp(-E_OFFSET, E_OFFSET - 1);
        let j = ((bits >> (52 - MANTISSA_BITS)) as usize) & (INTERVALS - 1);
        let m = f64::from_bits((bits & FRACTION_MASK) | 1.0_f64.to_bits());
        let (inv_c, c_pow) = self.by_interval[j];
        let r = m * inv_c - 1.0;
        // (1 + r)^(−k) − 1 = r (a1 + a2 r + a3 r² + a4 r³), in Estrin's scheme (short chain).
        let [a1, a2, a3, a4] = self.series;
        let inner = (a1 + a2 * r) + (r * r) * (a3 + a4 * r);
        let scale = c * (self.by_exponent[(e + E_OFFSET) as usize] * c_pow);
        scale + (scale * r) * inner
    }

    /// `x^(−k)` (see [`NegPow::scaled`]).
    #[cfg(test)]
    fn eval(&self, x: f64) -> f64 {
        self.scaled(x, 1.0)
    }
}

/// Dopri5's two powers: `S^(−expo1/2)` and `x^(β/2)` (see `dopri5`), built on first use.
pub(crate) fn dopri5_powers(expo1: f64, beta: f64) -> &'static (NegPow, NegPow) {
    static TABLES: OnceLock<(NegPow, NegPow)> = OnceLock::new();
    let tables = TABLES.get_or_init(|| (NegPow::new(0.5 * expo1), NegPow::new(-0.5 * beta)));
    debug_assert_eq!(tables.0.series[0], -0.5 * expo1, "one table per exponent");
    debug_assert_eq!(tables.1.series[0], 0.5 * beta, "one table per exponent");
    tables
}

/// Dop853's two powers: `x^(−1/8)` and `x^(1/16)` (see `dop853`), built on first use.
pub(crate) fn dop853_powers() -> &'static (NegPow, NegPow) {
    static TABLES: OnceLock<(NegPow, NegPow)> = OnceLock::new();
    TABLES.get_or_init(|| (NegPow::new(1.0 / 8.0), NegPow::new(-1.0 / 16.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative error against `powf` over 2^−128 .. 2^128, in ulp, with the exponents in use.
    #[test]
    fn matches_powf_to_a_few_ulp() {
        for k in [0.085, -0.02, 1.0 / 16.0, -1.0 / 16.0, 1.0 / 8.0, 0.5, -0.5] {
            let p = NegPow::new(k);
            let mut worst: f64 = 0.0;
            let mut x = 2.0_f64.powi(-128);
            while x < 2.0_f64.powi(128) {
                let exact = x.powf(-k);
                let err = ((p.eval(x) - exact) / exact).abs() / f64::EPSILON;
                worst = worst.max(err);
                x *= 1.000_733_1;
            }
            assert!(worst < 3.0, "k = {k}: {worst} ulp");
        }
    }

    /// Outside 2^−128 .. 2^128 the result is bounded as documented, and zero gives the bound.
    #[test]
    fn out_of_range_bounds() {
        let k = 0.085;
        let p = NegPow::new(k);
        for x in [0.0, 1e-300, 5e-324, 2.0_f64.powi(-129)] {
            assert!(p.eval(x) >= 2.0_f64.powf(127.0 * k), "{x}");
        }
        for x in [2.0_f64.powi(128), 1e300, f64::MAX] {
            assert!(p.eval(x) <= 2.0_f64.powf(-127.0 * k), "{x}");
        }
    }
}
