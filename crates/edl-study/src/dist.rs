//! Probability distributions of the Monte Carlo dispersions, sampled by inverse transform.
//!
//! Every dispersed parameter consumes exactly one uniform variate `u ∈ (0, 1)` per run (52
//! random bits of the run's generator, offset by half a unit so that 0 and 1 never occur).
//! The value is `x = F⁻¹(u)` with the distribution's quantile function:
//!
//! | distribution | parameters | quantile `F⁻¹(u)` |
//! |---|---|---|
//! | `Normal` | mean μ, std σ | μ + σ Φ⁻¹(u) |
//! | `TruncatedNormal` | μ, σ, low a, high b | μ + σ Φ⁻¹(Φ(α) + u (Φ(β) − Φ(α))), α = (a−μ)/σ, β = (b−μ)/σ |
//! | `Uniform` | low a, high b | a + u (b − a) |
//! | `Triangular` | low a, mode c, high b | a + √(u (b−a)(c−a)) for u < (c−a)/(b−a), else b − √((1−u)(b−a)(b−c)) |
//! | `LogNormal` | median m, σ of ln | m exp(σ Φ⁻¹(u)) |
//! | `Choice` | values v₀ … vₙ₋₁ | v_k with k = min(⌊u n⌋, n − 1) |
//!
//! `Choice(values: [..])` draws one element of a list, each with probability 1/n (to within
//! 2⁻⁵², the resolution of u), from the same single uniform as every other distribution, so
//! it is reproducible from (seed, run index) exactly like them. The values are all numbers
//! (`Choice(values: [0.5, 0.8, 1.2])`: the drawn number is the parameter's value) or all
//! strings (`Choice(values: ["soundings/a.txt", "soundings/b.txt"])`: the drawn string is
//! written into the case, for a string-valued field such as `wind.Sounding.path`). A Choice
//! needs mode `Absolute` (the value is the drawn element), at least one value, and cannot be
//! part of a correlation (a copula needs an ordered variable); a list of strings needs a
//! string field and a list of numbers a numeric one. Relative file paths among the strings
//! mean what they mean in the base case: relative to the base case file's folder (to the study
//! file's folder for an inline base case), since they are written into the case verbatim.
//! [`Distribution::quantile`] of a Choice gives the drawn number, or for strings the drawn
//! string's position k in the list (the study maps it to the string).
//!
//! Correlated parameters use a Gaussian copula: the standard normal scores z = Φ⁻¹(u) of the
//! correlated group are mixed, z' = L z, with L the Cholesky factor of the correlation matrix
//! (C = L Lᵀ), and mapped back through u' = Φ(z'). For normal (and lognormal, in ln) marginals
//! the Pearson correlation is exactly C; for the others the rank correlation is close to C
//! (Spearman ρ_S = (6/π) asin(C/2), within 0.02 of C).
//!
//! Φ is computed from `erfc` (libm, the musl/FreeBSD implementation, < 1 ulp), Φ⁻¹ by
//! P. J. Acklam's rational approximation (relative error 1.15e-9) polished by one Halley step
//! on Φ, which brings it to about 1e-15. Both are pure functions of their argument, so the
//! samples are bit-identical wherever the same binary runs.

use edl_core::limits::Bounds;
use serde::{Deserialize, Serialize};

/// Largest magnitude of a distribution's location parameters (mean, low, high, mode), of its
/// scales (std, median), and of any value a dispersion can give its parameter: sums and
/// squares of up to a million such values stay finite in the statistics.
pub const MAX_MAGNITUDE: f64 = 1e100;
/// Largest `sigma_ln` of a `LogNormal` (e^(10 · 37.5) is still finite).
pub const MAX_SIGMA_LN: f64 = 10.0;
const LOCATION: Bounds = Bounds::closed(-MAX_MAGNITUDE, MAX_MAGNITUDE, "");
const SCALE: Bounds = Bounds::above(0.0, MAX_MAGNITUDE, "");

/// Standard normal cumulative distribution function Φ(z) = ½ erfc(−z/√2).
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z * std::f64::consts::FRAC_1_SQRT_2)
}

/// Standard normal density φ(z).
pub fn normal_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// Standard normal quantile Φ⁻¹(p) for p in (0, 1); ±∞ at 0 and 1, NaN outside.
pub fn normal_quantile(p: f64) -> f64 {
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    // Acklam's coefficients.
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    let x = if p < P_LOW {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // One Halley step on Φ(x) − p = 0 (error in the upper tail computed from the complement).
    // Φ(x) − p = (1 − p) − Q(x) with Q(x) = ½ erfc(x/√2) keeps precision for p near 1.
    let e = if p > 0.5 {
        (1.0 - p) - 0.5 * libm::erfc(x * std::f64::consts::FRAC_1_SQRT_2)
    } else {
        normal_cdf(x) - p
    };
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    let refined = x - u / (1.0 + 0.5 * x * u);
    if refined.is_finite() { refined } else { x }
}

/// A dispersion's probability distribution (parameters in the units of its mode, see
/// [`Mode`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Distribution {
    /// Normal with `mean` (default 0) and standard deviation `std` > 0.
    Normal {
        /// Mean (default 0).
        #[serde(default)]
        mean: f64,
        /// Standard deviation, > 0.
        std: f64,
    },
    /// Normal with `mean` (default 0) and `std`, restricted to [low, high].
    TruncatedNormal {
        /// Mean of the parent normal (default 0).
        #[serde(default)]
        mean: f64,
        /// Standard deviation of the parent normal, > 0.
        std: f64,
        /// Lower bound.
        low: f64,
        /// Upper bound, > low.
        high: f64,
    },
    /// Uniform on [low, high].
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound, > low.
        high: f64,
    },
    /// Triangular on [low, high] with the given mode.
    Triangular {
        /// Lower bound.
        low: f64,
        /// Most likely value, low ≤ mode ≤ high.
        mode: f64,
        /// Upper bound, > low.
        high: f64,
    },
    /// Lognormal: `median · exp(sigma_ln · z)`, z standard normal.
    LogNormal {
        /// Median, > 0 (default 1: a multiplicative factor, use with mode `Factor`).
        #[serde(default = "one")]
        median: f64,
        /// Standard deviation of the logarithm, > 0.
        sigma_ln: f64,
    },
    /// One element of `values`, each with probability 1/n (mode `Absolute` only).
    Choice {
        /// The values: all numbers or all strings, at least one.
        values: Vec<ChoiceValue>,
    },
}

/// One value of a [`Distribution::Choice`]: a number or a string (written as such in RON).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
#[non_exhaustive]
pub enum ChoiceValue {
    /// A number.
    Number(f64),
    /// A string (a file path, a name).
    Text(String),
}

impl ChoiceValue {
    /// The number, for a numeric value.
    pub fn as_number(&self) -> Option<f64> {
        match self {
            ChoiceValue::Number(x) => Some(*x),
            ChoiceValue::Text(_) => None,
        }
    }

    /// The string, for a string value.
    pub fn as_text(&self) -> Option<&str> {
        match self {
            ChoiceValue::Number(_) => None,
            ChoiceValue::Text(s) => Some(s),
        }
    }
}

/// The position drawn by a `Choice` of `n` values from the uniform `u ∈ (0, 1)`:
/// min(⌊u n⌋, n − 1) (the minimum guards the rounding of u n for u next to 1).
pub fn choice_index(u: f64, n: usize) -> usize {
    let k = (u * n as f64).floor();
    if k >= 0.0 {
        (k as usize).min(n.saturating_sub(1))
    } else {
        0
    }
}

fn one() -> f64 {
    1.0
}

/// How a drawn variate δ becomes the parameter's value x, given the nominal value x₀.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Mode {
    /// x = δ: the distribution is the parameter's own (absolute, in its units).
    Absolute,
    /// x = x₀ + δ: an absolute deviation from the nominal.
    Offset,
    /// x = x₀ (1 + δ): a relative deviation (δ = 0.1 is +10 %).
    Relative,
    /// x = x₀ δ: a multiplicative factor (δ = 1.1 is +10 %), natural for `LogNormal`.
    Factor,
}

impl Mode {
    /// Applies the mode to a variate.
    pub fn apply(self, nominal: f64, delta: f64) -> f64 {
        match self {
            Mode::Absolute => delta,
            Mode::Offset => nominal + delta,
            Mode::Relative => nominal * (1.0 + delta),
            Mode::Factor => nominal * delta,
        }
    }
}

impl Distribution {
    /// Checks the parameters; the error names the parameter (`std`, `high`, ...) and says
    /// why, with the allowed range. Locations and means lie in ±[`MAX_MAGNITUDE`], scales in
    /// (0, [`MAX_MAGNITUDE`]], `sigma_ln` in (0, [`MAX_SIGMA_LN`]]: every draw is then finite.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        use edl_core::limits::format_number as f;
        let within = |name: &'static str, x: f64, bounds: Bounds| {
            bounds
                .check(x)
                .map_err(|reason| (name, format!("{name} = {} {reason}", f(x))))
        };
        let location = |name: &'static str, x: f64| within(name, x, LOCATION);
        let ordered = |low: f64, high: f64| {
            location("low", low)?;
            location("high", high)?;
            if high > low {
                Ok(())
            } else {
                Err((
                    "high",
                    format!("high = {} must be greater than low = {}", f(high), f(low)),
                ))
            }
        };
        match *self {
            Distribution::Normal { mean, std } => {
                location("mean", mean)?;
                within("std", std, SCALE)
            }
            Distribution::TruncatedNormal {
                mean,
                std,
                low,
                high,
            } => {
                location("mean", mean)?;
                within("std", std, SCALE)?;
                ordered(low, high)?;
                let (a, b) = ((low - mean) / std, (high - mean) / std);
                if normal_cdf(b) - normal_cdf(a) <= 1e-300 {
                    return Err((
                        "low",
                        format!(
                            "[{}, {}] holds no probability of the normal ({}, {})",
                            f(low),
                            f(high),
                            f(mean),
                            f(std)
                        ),
                    ));
                }
                Ok(())
            }
            Distribution::Uniform { low, high } => ordered(low, high),
            Distribution::Triangular { low, mode, high } => {
                ordered(low, high)?;
                location("mode", mode)?;
                if (low..=high).contains(&mode) {
                    Ok(())
                } else {
                    Err((
                        "mode",
                        format!("mode = {} lies outside [{}, {}]", f(mode), f(low), f(high)),
                    ))
                }
            }
            Distribution::LogNormal { median, sigma_ln } => {
                within("median", median, SCALE)?;
                within("sigma_ln", sigma_ln, Bounds::above(0.0, MAX_SIGMA_LN, ""))
            }
            Distribution::Choice { ref values } => {
                let Some(first) = values.first() else {
                    return Err(("values", "the list of values is empty".into()));
                };
                let text = first.as_text().is_some();
                for (k, v) in values.iter().enumerate() {
                    match v {
                        ChoiceValue::Number(x) if text => {
                            return Err((
                                "values",
                                format!(
                                    "value {k} is the number {}, but value 0 is a string: the values must all be strings or all numbers",
                                    f(*x)
                                ),
                            ));
                        }
                        ChoiceValue::Text(s) if !text => {
                            return Err((
                                "values",
                                format!(
                                    "value {k} is the string \"{s}\", but value 0 is a number: the values must all be numbers or all strings"
                                ),
                            ));
                        }
                        ChoiceValue::Number(x) => {
                            LOCATION.check(*x).map_err(|reason| {
                                ("values", format!("value {k} = {} {reason}", f(*x)))
                            })?;
                        }
                        ChoiceValue::Text(s) if s.is_empty() => {
                            return Err(("values", format!("value {k} is an empty string")));
                        }
                        ChoiceValue::Text(_) => {}
                    }
                }
                Ok(())
            }
        }
    }

    /// Whether this is a `Choice` of strings (a string-valued parameter).
    pub fn is_text_choice(&self) -> bool {
        matches!(self, Distribution::Choice { values } if values.first().is_some_and(|v| v.as_text().is_some()))
    }

    /// The smallest and largest value a draw can take: the quantile at the ends of the
    /// uniforms a run can feed it (`unit_open` gives [2⁻⁵³, 1 − 2⁻⁵³]; a correlated
    /// parameter's copula can reach [`f64::MIN_POSITIVE`, 1 − ε/2], the wider range used here).
    /// Every quantile function is monotone, so these bound every draw; a `Choice` (not
    /// ordered) gives the smallest and largest of its numbers (of its positions, for strings).
    pub fn extremes(&self) -> (f64, f64) {
        if let Distribution::Choice { values } = self {
            return values
                .iter()
                .enumerate()
                .map(|(k, v)| v.as_number().unwrap_or(k as f64))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                });
        }
        (
            self.quantile(f64::MIN_POSITIVE),
            self.quantile(1.0 - f64::EPSILON / 2.0),
        )
    }

    /// The quantile function F⁻¹(u), u in (0, 1).
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Distribution::Normal { mean, std } => mean + std * normal_quantile(u),
            Distribution::TruncatedNormal {
                mean,
                std,
                low,
                high,
            } => {
                let (a, b) = ((low - mean) / std, (high - mean) / std);
                // Work in the tail where Φ is small to keep precision (symmetry for a > 0).
                let x = if a > 0.0 {
                    let (pa, pb) = (normal_cdf(-a), normal_cdf(-b));
                    mean - std * normal_quantile(pa - u * (pa - pb))
                } else {
                    let (pa, pb) = (normal_cdf(a), normal_cdf(b));
                    mean + std * normal_quantile(pa + u * (pb - pa))
                };
                x.clamp(low, high)
            }
            Distribution::Uniform { low, high } => low + u * (high - low),
            Distribution::Triangular { low, mode, high } => {
                let width = high - low;
                let split = (mode - low) / width;
                if u < split {
                    low + (u * width * (mode - low)).sqrt()
                } else {
                    high - ((1.0 - u) * width * (high - mode)).sqrt()
                }
            }
            Distribution::LogNormal { median, sigma_ln } => {
                median * (sigma_ln * normal_quantile(u)).exp()
            }
            Distribution::Choice { ref values } => {
                let k = choice_index(u, values.len());
                match values.get(k) {
                    Some(ChoiceValue::Number(x)) => *x,
                    _ => k as f64,
                }
            }
        }
    }

    /// The theoretical mean and variance (for tests and reports).
    pub fn mean_variance(&self) -> (f64, f64) {
        match *self {
            Distribution::Normal { mean, std } => (mean, std * std),
            Distribution::TruncatedNormal {
                mean,
                std,
                low,
                high,
            } => {
                let (a, b) = ((low - mean) / std, (high - mean) / std);
                let z = normal_cdf(b) - normal_cdf(a);
                let (pa, pb) = (normal_pdf(a), normal_pdf(b));
                let m = mean + std * (pa - pb) / z;
                let v = std * std * (1.0 + (a * pa - b * pb) / z - ((pa - pb) / z).powi(2));
                (m, v)
            }
            Distribution::Uniform { low, high } => {
                (0.5 * (low + high), (high - low).powi(2) / 12.0)
            }
            Distribution::Triangular { low, mode, high } => (
                (low + mode + high) / 3.0,
                (low * low + mode * mode + high * high - low * mode - low * high - mode * high)
                    / 18.0,
            ),
            Distribution::LogNormal { median, sigma_ln } => {
                let s2 = sigma_ln * sigma_ln;
                (
                    median * (0.5 * s2).exp(),
                    median * median * s2.exp() * (s2.exp() - 1.0),
                )
            }
            Distribution::Choice { ref values } => {
                // Of the numbers, or of the positions 0 … n − 1 for strings.
                let n = values.len().max(1) as f64;
                let x = |k: usize, v: &ChoiceValue| v.as_number().unwrap_or(k as f64);
                let mean = values.iter().enumerate().map(|(k, v)| x(k, v)).sum::<f64>() / n;
                let var = values
                    .iter()
                    .enumerate()
                    .map(|(k, v)| (x(k, v) - mean).powi(2))
                    .sum::<f64>()
                    / n;
                (mean, var)
            }
        }
    }
}

/// Smallest pivot d_i = C_ii − Σ_{k<i} L_ik² of [`cholesky_correlation`]: a correlation matrix
/// whose pivot is at most this is singular to working precision and rejected.
const MIN_PIVOT: f64 = 1e-12;

/// Cholesky factor L (lower triangular, row-major n×n, zeros above the diagonal) of a symmetric
/// positive-definite matrix, by nalgebra's [`nalgebra::linalg::Cholesky`].
/// Errors if the matrix is not symmetric, has a non-unit diagonal (for correlations), or is not
/// positive definite (a pivot at most 10⁻¹²).
///
/// nalgebra subtracts the products L_ik L_jk from C_ij one at a time (column by column); for
/// the 2×2 matrices of the examples this is the same arithmetic as Σ first, then C_ij − Σ, so
/// their factors (and the studies' samples) are those of the hand-written factorisation this
/// replaced, bit for bit.
pub fn cholesky_correlation(matrix: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
    use edl_core::limits::format_number as fmt;
    let n = matrix.len();
    // Every row's length first: the symmetry check below reads the transposed entries.
    if let Some((i, row)) = matrix.iter().enumerate().find(|(_, r)| r.len() != n) {
        return Err(format!("row {i} has {} entries, expected {n}", row.len()));
    }
    for (i, row) in matrix.iter().enumerate() {
        if (row[i] - 1.0).abs() > 1e-12 {
            return Err(format!(
                "diagonal entry [{i}][{i}] = {} must be 1",
                fmt(row[i])
            ));
        }
        for (j, &c) in row.iter().enumerate() {
            if !c.is_finite() || c.abs() > 1.0 {
                return Err(format!(
                    "entry [{i}][{j}] = {} is not a correlation in [-1, 1]",
                    fmt(c)
                ));
            }
            if (c - matrix[j][i]).abs() > 1e-12 {
                return Err(format!(
                    "not symmetric: [{i}][{j}] = {} but [{j}][{i}] = {}",
                    fmt(c),
                    fmt(matrix[j][i])
                ));
            }
        }
    }
    let c = nalgebra::DMatrix::from_fn(n, n, |i, j| matrix[i][j]);
    // A pivot that is zero or negative is replaced by the substitute, so the factorisation
    // always finishes and the first small pivot is found below (with its true value).
    let l = nalgebra::linalg::Cholesky::new_with_substitute(c, f64::MIN_POSITIVE)
        .ok_or_else(|| "not positive definite".to_string())?
        .unpack();
    for i in 0..n {
        if l[(i, i)] * l[(i, i)] <= MIN_PIVOT {
            let d = matrix[i][i] - (0..i).map(|k| l[(i, k)] * l[(i, k)]).sum::<f64>();
            return Err(format!("not positive definite (pivot {i} is {})", fmt(d)));
        }
    }
    Ok((0..n)
        .map(|i| (0..n).map(|j| l[(i, j)]).collect())
        .collect())
}

/// A uniform variate in (0, 1) from the top 52 random bits k: (2k + 1) / 2⁵³, exact in f64,
/// symmetric about ½, never 0 or 1.
pub fn unit_open(bits: u64) -> f64 {
    (((bits >> 12) << 1) | 1) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn normal_cdf_and_quantile_reference_values() {
        // Reference values (Abramowitz & Stegun table 26.1 / standard tables).
        assert_relative_eq!(normal_cdf(0.0), 0.5, epsilon = 1e-16);
        assert_relative_eq!(normal_cdf(1.0), 0.841_344_746_068_542_9, epsilon = 1e-15);
        assert_relative_eq!(
            normal_cdf(-3.0),
            0.001_349_898_031_630_094_6,
            max_relative = 1e-13
        );
        assert_relative_eq!(
            normal_quantile(0.975),
            1.959_963_984_540_054,
            epsilon = 1e-13
        );
        assert_relative_eq!(
            normal_quantile(0.001),
            -3.090_232_306_167_813_5,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            normal_quantile(1e-10),
            -6.361_340_902_404_056,
            epsilon = 1e-10
        );
        for k in 1..1000 {
            let p = f64::from(k) / 1000.0;
            assert_relative_eq!(normal_cdf(normal_quantile(p)), p, max_relative = 1e-14);
        }
    }

    #[test]
    fn validation_rejects_impossible() {
        assert!(
            Distribution::Normal {
                mean: 0.0,
                std: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Distribution::Uniform {
                low: 1.0,
                high: 1.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Distribution::Triangular {
                low: 0.0,
                mode: 2.0,
                high: 1.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Distribution::LogNormal {
                median: -1.0,
                sigma_ln: 0.1
            }
            .validate()
            .is_err()
        );
        assert!(
            Distribution::TruncatedNormal {
                mean: 0.0,
                std: 1.0,
                low: 40.0,
                high: 41.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Distribution::Normal {
                mean: f64::NAN,
                std: 1.0
            }
            .validate()
            .is_err()
        );
        // Parameters that would make a draw or the statistics overflow are refused by name.
        let (field, message) = Distribution::Uniform {
            low: -0.1,
            high: 1e308,
        }
        .validate()
        .unwrap_err();
        assert_eq!(field, "high");
        assert_eq!(message, "high = 1e308 must lie in [-1e100, 1e100]");
        let (field, _) = Distribution::LogNormal {
            median: 1.0,
            sigma_ln: 50.0,
        }
        .validate()
        .unwrap_err();
        assert_eq!(field, "sigma_ln");
        // The extreme draws of a standard normal: Φ⁻¹ at the ends of the copula's range.
        let (lo, hi) = Distribution::Normal {
            mean: 0.0,
            std: 1.0,
        }
        .extremes();
        assert!(
            (-38.5..-37.0).contains(&lo) && (8.0..8.6).contains(&hi),
            "{lo} {hi}"
        );
    }

    #[test]
    fn cholesky_of_known_matrix() {
        let l = cholesky_correlation(&[vec![1.0, 0.6], vec![0.6, 1.0]]).unwrap();
        assert_relative_eq!(l[1][0], 0.6, epsilon = 1e-15);
        assert_relative_eq!(l[1][1], 0.8, epsilon = 1e-15);
        assert_eq!(
            cholesky_correlation(&[vec![1.0, 1.0], vec![1.0, 1.0]]).unwrap_err(),
            "not positive definite (pivot 1 is 0)"
        );
        // Equicorrelation 0.5: L = [[1, 0, 0], [1/2, √3/2, 0], [1/2, 1/(2√3), √(2/3)]].
        let c = [
            vec![1.0, 0.5, 0.5],
            vec![0.5, 1.0, 0.5],
            vec![0.5, 0.5, 1.0],
        ];
        let l = cholesky_correlation(&c).unwrap();
        let expected = [
            [1.0, 0.0, 0.0],
            [0.5, 0.75f64.sqrt(), 0.0],
            [0.5, 0.5 / 3f64.sqrt(), (2.0f64 / 3.0).sqrt()],
        ];
        for i in 0..3 {
            for j in 0..3 {
                assert_relative_eq!(l[i][j], expected[i][j], epsilon = 1e-15);
            }
        }
        // A short last row is reported, not read past its end.
        let ragged = [vec![1.0, 0.5, 0.2], vec![0.5, 1.0, 0.1], vec![0.2]];
        assert_eq!(
            cholesky_correlation(&ragged).unwrap_err(),
            "row 2 has 1 entries, expected 3"
        );
        assert!(cholesky_correlation(&[vec![1.0, 0.5], vec![0.4, 1.0]]).is_err());
        assert!(
            cholesky_correlation(&[
                vec![1.0, 0.9, 0.9],
                vec![0.9, 1.0, -0.9],
                vec![0.9, -0.9, 1.0]
            ])
            .is_err()
        );
    }

    #[test]
    fn mode_application() {
        assert_eq!(Mode::Absolute.apply(10.0, 3.0), 3.0);
        assert_eq!(Mode::Offset.apply(10.0, 3.0), 13.0);
        assert_relative_eq!(Mode::Relative.apply(10.0, 0.1), 11.0, epsilon = 1e-14);
        assert_eq!(Mode::Factor.apply(10.0, 1.5), 15.0);
    }

    #[test]
    fn unit_open_is_inside() {
        assert!(unit_open(0) > 0.0);
        assert!(unit_open(u64::MAX) < 1.0);
    }
}
