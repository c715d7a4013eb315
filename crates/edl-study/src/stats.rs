//! Statistics of study results.
//!
//! - Mean and sample standard deviation (divisor n − 1; 0 for n = 1), two-pass.
//! - Percentiles by linear interpolation between order statistics (Hyndman & Fan type 7, the
//!   default of R and NumPy): for sorted x₀ ≤ … ≤ x_{n−1}, position h = (n − 1) p,
//!   Q(p) = x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋).
//! - Wilson score interval for a proportion k/n (Wilson 1927): with z = 1.959964 (95 %),
//!   centre (p̂ + z²/2n)/(1 + z²/n), half-width z/(1 + z²/n) · √(p̂(1 − p̂)/n + z²/4n²).
//! - Spearman rank correlation: Pearson correlation of the ranks, ties given their mean rank.
//! - Standardised regression coefficients (SRC): the least-squares coefficients of the
//!   standardised output on the standardised inputs, y* = Σ βⱼ xⱼ* with x* = (x − x̄)/s_x;
//!   solved from the normal equations (Z*ᵀZ*) β = Z*ᵀy* with the p × p Gram matrix Z*ᵀZ*
//!   (n − 1 times the inputs' correlation matrix) by its SVD (nalgebra), singular values below
//!   1e-12 of the largest taken as zero, so that collinear inputs share their coefficient
//!   (a constant input gets 0). R² = 1 − SS_res/SS_tot, with the residuals of every run,
//!   tells how linear the model is (SRCs are meaningful when R² is near 1; Saltelli et al.,
//!   *Global Sensitivity Analysis*, 2008).
//!   Why normal equations and not the SVD of the n × p design matrix: the memory. The SVD
//!   holds the design matrix, its working copy and U, three n × p matrices (264 MB for a
//!   million runs of 11 inputs); the Gram matrix holds the standardised inputs once and
//!   each output as it is solved ([`src_with`]). The price is the conditioning: the Gram matrix
//!   has the square of the design matrix's condition number κ, so the coefficients carry a
//!   relative error of about κ²·1e-16; the inputs of a study are independent or mildly
//!   correlated draws (κ of 1 to 3: errors near 1e-15, below the digits written), and inputs
//!   more collinear than κ = 1e6 fall under the cut above.

use std::borrow::Cow;

use nalgebra::DMatrix;
use rayon::prelude::*;

/// The quantiles reported per metric.
pub const QUANTILES: [(&str, f64); 5] = [
    ("p1", 0.01),
    ("p5", 0.05),
    ("p50", 0.50),
    ("p95", 0.95),
    ("p99", 0.99),
];

/// Summary statistics of one metric.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// Minimum.
    pub min: f64,
    /// p1, p5, p50, p95, p99 (see [`QUANTILES`]).
    pub quantiles: [f64; 5],
    /// Maximum.
    pub max: f64,
}

impl Summary {
    /// Whether every statistic is finite (sums of values near ±1e308 overflow).
    pub fn is_finite(&self) -> bool {
        [self.mean, self.std, self.min, self.max]
            .iter()
            .chain(&self.quantiles)
            .all(|x| x.is_finite())
    }
}

/// Statistics of `values` (non-empty, finite); `None` when empty.
pub fn summarize(values: &[f64]) -> Option<Summary> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let quantiles = QUANTILES.map(|(_, p)| percentile_sorted(&sorted, p));
    Some(Summary {
        n,
        mean,
        std: var.sqrt(),
        min: sorted[0],
        quantiles,
        max: sorted[n - 1],
    })
}

/// Type-7 percentile of sorted data (p in [0, 1]).
pub fn percentile_sorted(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// 95 % Wilson score interval for k successes in n trials: (low, high). (0, 1) for n = 0.
pub fn wilson_interval(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let nf = n as f64;
    let p = k as f64 / nf;
    let z2 = z * z;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = z / denom * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Ranks 1..=n, ties at their mean rank.
pub fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
    let mut out = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            out[k] = rank;
        }
        i = j + 1;
    }
    out
}

/// Pearson correlation; 0 when either side is constant.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    if n < 2 {
        return 0.0;
    }
    let mx = x[..n].iter().sum::<f64>() / n as f64;
    let my = y[..n].iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x[..n].iter().zip(&y[..n]) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx <= 0.0 || syy <= 0.0 {
        0.0
    } else {
        (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0)
    }
}

/// Spearman rank correlation.
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    pearson(&ranks(x), &ranks(y))
}

/// A standardised linear fit of several outputs on the same inputs.
#[derive(Clone, Debug)]
pub struct SrcFit {
    /// coefficients\[output\]\[input\].
    pub coefficients: Vec<Vec<f64>>,
    /// R² per output.
    pub r_squared: Vec<f64>,
}

fn standardize(column: &[f64]) -> Option<Vec<f64>> {
    let n = column.len() as f64;
    let mean = column.iter().sum::<f64>() / n;
    let var = column.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let s = var.sqrt();
    if !(s > 0.0 && s.is_finite()) || s <= 1e-14 * mean.abs() {
        return None;
    }
    Some(column.iter().map(|x| (x - mean) / s).collect())
}

/// SRCs of every output column on every input column (all columns of equal length n > p + 1).
/// Constant inputs get 0; constant outputs get all-zero coefficients and R² = 0.
pub fn src(inputs: &[Vec<f64>], outputs: &[Vec<f64>]) -> Option<SrcFit> {
    src_with(
        inputs.len(),
        &|j| Cow::Borrowed(inputs[j].as_slice()),
        outputs.len(),
        &|k| Cow::Borrowed(outputs[k].as_slice()),
    )
}

/// Singular values of the Gram matrix below this fraction of the largest are taken as zero.
const GRAM_CUT: f64 = 1e-12;

/// [`src`] of the `p` inputs and `m` outputs that `input` and `output` give, each asked for
/// when it is needed: a study's columns are never all copied. What is held at once is the
/// standardised inputs that vary (n × p values) and, on each worker, one output (module docs).
pub fn src_with<'a>(
    p: usize,
    input: &dyn Fn(usize) -> Cow<'a, [f64]>,
    m: usize,
    output: &(dyn Fn(usize) -> Cow<'a, [f64]> + Sync),
) -> Option<SrcFit> {
    if p == 0 {
        return None;
    }
    let n = input(0).len();
    if n < p + 2 {
        return None;
    }
    let mut used = Vec::new();
    let mut z: Vec<Vec<f64>> = Vec::new();
    for j in 0..p {
        if let Some(column) = standardize(&input(j)) {
            used.push(j);
            z.push(column);
        }
    }
    let mut coefficients = vec![vec![0.0; p]; m];
    let mut r_squared = vec![0.0; m];
    if used.is_empty() {
        return Some(SrcFit {
            coefficients,
            r_squared,
        });
    }
    let q = used.len();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let gram = DMatrix::from_fn(q, q, |a, b| dot(&z[a], &z[b]));
    let svd = gram.svd(true, true);
    let cut = GRAM_CUT * svd.singular_values.max();
    let fits: Vec<Option<(DMatrix<f64>, f64)>> = (0..m)
        .into_par_iter()
        .map(|k| {
            let y = standardize(&output(k))?;
            let zty = DMatrix::from_fn(q, 1, |a, _| dot(&z[a], &y));
            let beta = svd.solve(&zty, cut).ok()?;
            let (mut ss_res, mut ss_tot) = (0.0, 0.0);
            for (i, yi) in y.iter().enumerate() {
                let fitted: f64 = (0..q).map(|a| z[a][i] * beta[a]).sum();
                ss_res += (yi - fitted).powi(2);
                ss_tot += yi.powi(2);
            }
            let r2 = if ss_tot > 0.0 {
                (1.0 - ss_res / ss_tot).clamp(0.0, 1.0)
            } else {
                0.0
            };
            Some((beta, r2))
        })
        .collect();
    for (k, fit) in fits.into_iter().enumerate() {
        let Some((beta, r2)) = fit else { continue };
        r_squared[k] = r2;
        for (row, &j) in used.iter().enumerate() {
            let b = beta[row];
            coefficients[k][j] = if b.is_finite() { b } else { 0.0 };
        }
    }
    Some(SrcFit {
        coefficients,
        r_squared,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn summary_hand_computed() {
        // 1..=10: mean 5.5, sample variance 55/6; type-7 percentiles: p50 = 5.5,
        // p5 at h = 0.45 → 1.45, p95 at h = 8.55 → 9.55, p1 → 1.09, p99 → 9.91.
        let v: Vec<f64> = (1..=10).map(f64::from).rev().collect();
        let s = summarize(&v).unwrap();
        assert_eq!(s.n, 10);
        assert_relative_eq!(s.mean, 5.5, epsilon = 1e-15);
        assert_relative_eq!(s.std, (55.0_f64 / 6.0).sqrt(), epsilon = 1e-14);
        assert_eq!((s.min, s.max), (1.0, 10.0));
        let expected = [1.09, 1.45, 5.5, 9.55, 9.91];
        for (q, e) in s.quantiles.iter().zip(expected) {
            assert_relative_eq!(*q, e, epsilon = 1e-12);
        }
        let one = summarize(&[3.0]).unwrap();
        assert_eq!(
            (one.std, one.quantiles[0], one.quantiles[4]),
            (0.0, 3.0, 3.0)
        );
        assert!(summarize(&[]).is_none());
        // Finite values whose sum overflows: the statistics say so instead of holding inf.
        assert!(one.is_finite());
        assert!(!summarize(&[1.7e308, 1.7e308]).unwrap().is_finite());
    }

    #[test]
    fn wilson_reference_values() {
        // From the formula (checked against statsmodels' proportion_confint(method="wilson")):
        // k = 10, n = 100 → (0.0552291, 0.1743657); k = 0, n = 50 → (0, 0.0713476);
        // k = n = 20 → (0.8388748, 1).
        let (lo, hi) = wilson_interval(10, 100);
        assert_relative_eq!(lo, 0.055_229_137, epsilon = 1e-8);
        assert_relative_eq!(hi, 0.174_365_662, epsilon = 1e-8);
        let (lo, hi) = wilson_interval(0, 50);
        assert_eq!(lo, 0.0);
        assert_relative_eq!(hi, 0.071_347_599, epsilon = 1e-8);
        let (lo, hi) = wilson_interval(20, 20);
        assert_relative_eq!(lo, 0.838_874_842, epsilon = 1e-8);
        assert_relative_eq!(hi, 1.0, epsilon = 1e-15);
    }

    #[test]
    fn ranks_with_ties() {
        assert_eq!(ranks(&[10.0, 20.0, 20.0, 5.0]), [2.0, 3.5, 3.5, 1.0]);
        assert_relative_eq!(
            spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 8.0, 27.0, 64.0]),
            1.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            spearman(&[1.0, 2.0, 3.0, 4.0], &[4.0, 3.0, 2.0, 1.0]),
            -1.0,
            epsilon = 1e-15
        );
        // Hand-computed: ranks x = (1,2,3,4,5), y = (2,1,4,3,5): 1 − 6·4/(5·24) = 0.8.
        assert_relative_eq!(
            spearman(&[1.0, 2.0, 3.0, 4.0, 5.0], &[0.2, 0.1, 0.4, 0.3, 0.5]),
            0.8,
            epsilon = 1e-14
        );
    }

    /// Correlated inputs (corr 0.6) with exact linear data: SRC_j = b_j s_j / s_y whatever the
    /// correlation; two copies of one input share its coefficient (the pseudo-inverse's
    /// minimum-norm solution: 1/2 each).
    #[test]
    fn src_of_correlated_and_duplicated_inputs() {
        let n = 3000;
        let u = |k: usize, a: f64| ((k as f64 + 0.5) * a).fract() - 0.5;
        let x1: Vec<f64> = (0..n).map(|k| u(k, 0.618_033_988_749_895)).collect();
        let w: Vec<f64> = (0..n).map(|k| u(k, 0.754_877_666_246_693)).collect();
        let x2: Vec<f64> = (0..n).map(|k| 0.6 * x1[k] + 0.8 * w[k]).collect();
        let y: Vec<f64> = (0..n).map(|k| 2.0 * x1[k] - 5.0 * x2[k]).collect();
        let fit = src(&[x1.clone(), x2.clone()], std::slice::from_ref(&y)).unwrap();
        let sd = |v: &[f64]| summarize(v).unwrap().std;
        assert_relative_eq!(
            fit.coefficients[0][0],
            2.0 * sd(&x1) / sd(&y),
            epsilon = 1e-12
        );
        assert_relative_eq!(
            fit.coefficients[0][1],
            -5.0 * sd(&x2) / sd(&y),
            epsilon = 1e-12
        );
        assert_relative_eq!(fit.r_squared[0], 1.0, epsilon = 1e-12);
        let twice = src(&[x1.clone(), x1.clone()], std::slice::from_ref(&x1)).unwrap();
        for j in 0..2 {
            assert_relative_eq!(twice.coefficients[0][j], 0.5, epsilon = 1e-9);
        }
        assert_relative_eq!(twice.r_squared[0], 1.0, epsilon = 1e-12);
    }

    #[test]
    fn src_recovers_known_linear_model() {
        // y = 3 x1 − 2 x2 + 0 x3 with independent inputs of stds 1, 2, 5 (deterministic
        // quasi-random points). Exact linear data: SRC_j = b_j s_j / s_y, R² = 1.
        let n = 2000;
        let u = |k: usize, a: f64| ((k as f64 + 0.5) * a).fract() - 0.5;
        let x1: Vec<f64> = (0..n)
            .map(|k| u(k, 0.618_033_988_749_895) * 12f64.sqrt())
            .collect();
        let x2: Vec<f64> = (0..n)
            .map(|k| 2.0 * u(k, 0.754_877_666_246_693) * 12f64.sqrt())
            .collect();
        let x3: Vec<f64> = (0..n)
            .map(|k| 5.0 * u(k, 0.569_840_290_998_053) * 12f64.sqrt())
            .collect();
        let y: Vec<f64> = (0..n).map(|k| 3.0 * x1[k] - 2.0 * x2[k] + 7.0).collect();
        let constant = vec![1.0; n];
        let inputs = vec![x1.clone(), x2.clone(), x3.clone(), constant];
        let fit = src(&inputs, std::slice::from_ref(&y)).unwrap();
        let sd = |v: &[f64]| summarize(v).unwrap().std;
        let sy = sd(&y);
        assert_relative_eq!(fit.coefficients[0][0], 3.0 * sd(&x1) / sy, epsilon = 1e-10);
        assert_relative_eq!(fit.coefficients[0][1], -2.0 * sd(&x2) / sy, epsilon = 1e-10);
        assert!(fit.coefficients[0][2].abs() < 1e-10);
        assert_eq!(fit.coefficients[0][3], 0.0);
        assert_relative_eq!(fit.r_squared[0], 1.0, epsilon = 1e-12);
        // Spearman of a monotone single-input relation is 1.
        assert_relative_eq!(
            spearman(&x1, &x1.iter().map(|v| v.powi(3)).collect::<Vec<_>>()),
            1.0,
            epsilon = 1e-15
        );
    }
}
