//! Variable-order, quasi-constant-step BDF/NDF of orders 1 to 5: the `ode15s` analogue.
//!
//! The method of L. F. Shampine & M. W. Reichelt, "The MATLAB ODE suite", SIAM J. Sci. Comput.
//! 18 (1997) 1-22 (MATLAB's `ode15s` with its default NDFs); the implementation follows the
//! same backward-difference formulation as SciPy's `BDF` (which is modelled on `ode15s`).
//!
//! **Formula.** With the backward differences `∇^j y` on the equally spaced grid `t_{n+1} − i h`,
//! the numerical differentiation formula of order `k` is
//!
//! ```text
//!   Σ_{j=1..k} (1/j) ∇^j y_{n+1} − κ_k γ_k (y_{n+1} − y⁽⁰⁾_{n+1}) = h f(t_{n+1}, y_{n+1}),
//!   γ_k = Σ_{j=1..k} 1/j,   κ = (−0.1850, −1/9, −0.0823, −0.0415, 0)   (κ = 0: the BDF),
//! ```
//! where `y⁽⁰⁾_{n+1} = Σ_{j=0..k} ∇^j y_n` is the predictor. Writing `y_{n+1} = y⁽⁰⁾ + d`, it
//! becomes `d − c f(t_{n+1}, y⁽⁰⁾ + d) + ψ = 0` with `c = h / ((1 − κ_k) γ_k)` and
//! `ψ = Σ_{j=1..k} γ_j ∇^j y_n / ((1 − κ_k) γ_k)`.
//!
//! **Newton.** Simplified Newton with the matrix `I − c J`, `J ≈ ∂f/∂y`: at most 4 iterations,
//! stopped when the estimated contraction rate predicts convergence (`ρ/(1 − ρ)·‖Δ‖ < τ`,
//! `τ = max(10 ε / rtol, min(0.03, √rtol))`) or abandoned when it diverges. The Jacobian (from
//! [`crate::OdeSystem::jacobian`] or by forward differences with `δ_j = √(ε · max(1e-5, y_j²))`,
//! Hairer's increment in RADAU5) is kept across steps and re-evaluated only when Newton fails;
//! the LU factorisation of `I − c J` (nalgebra's fixed-size LU with partial pivoting) is kept as
//! long as `c` is unchanged, i.e. across all steps of equal size and order. A failed Newton
//! iteration with a fresh Jacobian halves the step.
//!
//! **Error and step size.** The local error is `e = (κ_k γ_k + 1/(k + 1)) d`, measured in the RMS
//! norm with `sk = atol + rtol·|y_{n+1}|`; a step with `‖e‖ > 1` is rejected and retried with
//! `h · max(0.2, s ‖e‖^(−1/(k+1)))`, `s = 0.9 (2·4 + 1)/(2·4 + iterations)`. After `k + 1` steps of
//! equal size the errors of orders `k − 1` and `k + 1` are estimated from `∇^k` and `∇^(k+2)`
//! (the same constants), and the order with the largest admissible step is taken, the step growing
//! by at most 10. A change of step rescales the differences to the new grid (the matrices
//! `R U` of Shampine & Reichelt).
//!
//! **Start.** Order 1 with Hairer's HINIT estimate for a first-order method (`iord = 2`).
//!
//! **Dense output.** The interpolating polynomial of order k through `y_{n+1}, y_n, …,
//! y_{n+1−k}` in Newton form (see [`crate::DenseStep::interpolate`]).
//!
//! **Shared with the other methods** (`skeleton`): the set-up (validation, HINIT), the event
//! handling and observer call of each accepted step, the result. Its own, because nothing in
//! it matches the explicit methods: the step size and order act on the table of differences
//! (rescaled on every change), a step is rejected by the Newton iteration as well as by the
//! error test, the Jacobian and LU are kept across steps, and the last step is cut, not
//! stretched, to `t_end`.

use nalgebra::{SMatrix, SVector};

use crate::common::initial_step;
use crate::dense::{DenseStep, Interpolant};
use crate::event::EventSet;
use crate::linalg::Lu;
use crate::options::{OdeSystem, Options, first_non_finite};
use crate::skeleton::{Run, adaptive_setup, empty_solution, first_derivative};
use crate::stats::{Solution, Stats};
use crate::{OdeError, Solver};

const MAX_ORDER: usize = 5;
const NEWTON_MAXITER: usize = 4;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
const KAPPA: [f64; MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// Variable-order (1-5) quasi-constant-step NDF/BDF for stiff systems (MATLAB `ode15s`).
/// See the module docs of the source for the formulas.
///
/// The Prothero–Robinson problem `y' = λ (y − cos t) − sin t`, `y(0) = 1`, has the solution
/// `y = cos t` for every `λ`; with `λ = −10⁶` it is stiff (an explicit method would need steps
/// below `2/|λ|` = 2 µs). Bdf with the analytic Jacobian `λ` takes a few hundred steps to
/// `t = 10` and stays within 1e-5 of `cos t`:
///
/// ```
/// use edl_ode::{Bdf, NoEvents, OdeSystem, Options, Solver};
/// use nalgebra::{Matrix1, SMatrix, SVector, Vector1};
///
/// struct ProtheroRobinson(f64);
/// impl OdeSystem<1> for ProtheroRobinson {
///     fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
///         Vector1::new(self.0 * (y[0] - t.cos()) - t.sin())
///     }
///     fn jacobian(&self, _t: f64, _y: &SVector<f64, 1>) -> Option<SMatrix<f64, 1, 1>> {
///         Some(Matrix1::new(self.0))
///     }
/// }
///
/// let sol = Bdf::new(Options::new(1e-6, 1e-8))
///     .integrate(&ProtheroRobinson(-1e6), 0.0, Vector1::new(1.0), 10.0, &NoEvents, |_| {})
///     .unwrap();
/// assert!((sol.y[0] - 10.0_f64.cos()).abs() < 1e-5);
/// assert!(sol.stats.steps() < 1_000, "{:?}", sol.stats);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Bdf<const N: usize> {
    options: Options<N>,
    max_order: usize,
    ndf: bool,
}

impl<const N: usize> Bdf<N> {
    /// A solver with the given options (validated when `integrate` is called): NDFs, orders 1-5.
    pub fn new(options: Options<N>) -> Self {
        Self {
            options,
            max_order: MAX_ORDER,
            ndf: true,
        }
    }

    /// Limits the order to `1..=5` (MATLAB's `MaxOrder`; values outside are clamped).
    pub fn with_max_order(mut self, order: usize) -> Self {
        self.max_order = order.clamp(1, MAX_ORDER);
        self
    }

    /// Uses the classical BDFs instead of the NDFs (MATLAB's `BDF = 'on'`).
    pub fn with_classical_bdf(mut self) -> Self {
        self.ndf = false;
        self
    }

    /// The options.
    pub fn options(&self) -> &Options<N> {
        &self.options
    }
}

/// The matrix R(order, factor) of Shampine & Reichelt: R[i][j] = Π_{m=1..i} (m − 1 − factor·j)/m.
#[allow(clippy::needless_range_loop)] // index form mirrors the formula
fn compute_r(order: usize, factor: f64) -> [[f64; MAX_ORDER + 1]; MAX_ORDER + 1] {
    let mut m = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
    for j in 0..=order {
        m[0][j] = 1.0;
    }
    for i in 1..=order {
        for j in 1..=order {
            m[i][j] = (i as f64 - 1.0 - factor * j as f64) / i as f64;
        }
    }
    // Cumulative product down the columns.
    for i in 1..=order {
        for j in 0..=order {
            m[i][j] *= m[i - 1][j];
        }
    }
    m
}

/// Rescales the differences D[0..=order] from step h to step factor·h.
#[allow(clippy::needless_range_loop)]
fn change_d<const N: usize>(d: &mut [SVector<f64, N>; MAX_ORDER + 3], order: usize, factor: f64) {
    let r = compute_r(order, factor);
    let u = compute_r(order, 1.0);
    // RU = R · U; D_new[j] = Σ_i RU[i][j] D[i].
    let mut ru = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
    for i in 0..=order {
        for j in 0..=order {
            let mut s = 0.0;
            for k in 0..=order {
                s += r[i][k] * u[k][j];
            }
            ru[i][j] = s;
        }
    }
    let old = *d;
    for j in 0..=order {
        let mut acc = SVector::<f64, N>::zeros();
        for i in 0..=order {
            acc += old[i] * ru[i][j];
        }
        d[j] = acc;
    }
}

fn rms_scaled<const N: usize>(v: &SVector<f64, N>, scale: &SVector<f64, N>) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let x = v[i] / scale[i];
        s += x * x;
    }
    (s / N as f64).sqrt()
}

impl<const N: usize> Bdf<N> {
    fn jacobian<S: OdeSystem<N>>(
        system: &S,
        t: f64,
        y: &SVector<f64, N>,
        f: Option<&SVector<f64, N>>,
        stats: &mut Stats,
    ) -> SMatrix<f64, N, N> {
        stats.jacobian_evaluations += 1;
        if let Some(j) = system.jacobian(t, y) {
            return j;
        }
        let f0 = match f {
            Some(f) => *f,
            None => {
                stats.rhs_evaluations += 1;
                system.rhs(t, y)
            }
        };
        let mut jac = SMatrix::<f64, N, N>::zeros();
        for j in 0..N {
            let delta = (f64::EPSILON * 1.0e-5_f64.max(y[j] * y[j])).sqrt();
            let mut yp = *y;
            yp[j] += delta;
            let delta = yp[j] - y[j];
            let fp = system.rhs(t, &yp);
            stats.rhs_evaluations += 1;
            jac.set_column(j, &((fp - f0) / delta));
        }
        jac
    }
}

impl<const N: usize> Solver<N> for Bdf<N> {
    fn integrate<S: OdeSystem<N>, E: EventSet<N>, O: FnMut(&DenseStep<'_, N>)>(
        &mut self,
        system: &S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        events: &E,
        observer: O,
    ) -> Result<Solution<N>, OdeError> {
        let opt = &self.options;
        let Some((dir, max_step)) = adaptive_setup(opt, t0, &y0, t_end)? else {
            return Ok(empty_solution(t0, y0));
        };
        let tol = &opt.tolerances;
        let max_order = self.max_order;

        // Method constants.
        let mut gamma = [0.0; MAX_ORDER + 2];
        for k in 1..=MAX_ORDER + 1 {
            gamma[k] = gamma[k - 1] + 1.0 / k as f64;
        }
        let mut alpha = [0.0; MAX_ORDER + 1];
        let mut error_const = [0.0; MAX_ORDER + 2];
        for k in 0..=MAX_ORDER {
            let kappa = if self.ndf { KAPPA[k] } else { 0.0 };
            alpha[k] = (1.0 - kappa) * gamma[k];
            error_const[k] = kappa * gamma[k] + 1.0 / (k as f64 + 1.0);
        }
        error_const[MAX_ORDER + 1] = 1.0 / (MAX_ORDER as f64 + 2.0);
        let rtol_ref = tol.rtol.max().max(100.0 * f64::EPSILON);
        let newton_tol = (10.0 * f64::EPSILON / rtol_ref).max(0.03f64.min(rtol_ref.sqrt()));

        let mut run = Run::new(events, observer, t0, &y0, opt.event_tolerance_s, dir);

        let mut t = t0;
        let f0 = first_derivative(system, t, &y0, &mut run.stats)?;
        let mut h_abs =
            initial_step(system, opt, t, &y0, &f0, dir, 2, max_step, &mut run.stats).abs();
        let mut d = [SVector::<f64, N>::zeros(); MAX_ORDER + 3];
        d[0] = y0;
        d[1] = f0 * (h_abs * dir);
        let mut order = 1usize;
        let mut n_equal_steps = 0usize;
        let mut jac = Self::jacobian(system, t, &y0, Some(&f0), &mut run.stats);
        let mut lu: Option<Lu<N>> = None;
        let mut nstep = 0usize;
        let mut limits = opt.step_limits();
        let id = SMatrix::<f64, N, N>::identity();

        loop {
            // ---- one step ----
            let mut min_step = (10.0 * f64::EPSILON * t.abs()).max(opt.h_min);
            if h_abs > max_step {
                change_d(&mut d, order, max_step / h_abs);
                h_abs = max_step;
                n_equal_steps = 0;
                lu = None;
            } else if h_abs < min_step && opt.h_min > 0.0 {
                change_d(&mut d, order, min_step / h_abs);
                h_abs = min_step;
                n_equal_steps = 0;
                lu = None;
            }
            let mut current_jac = false;
            let mut last_nonfinite: Option<usize> = None;
            let (t_new, y_new, d_corr, h, safety, error_norm, scale) = loop {
                if limits.due(nstep) {
                    limits.check(nstep, t, h_abs * dir)?;
                }
                if h_abs < min_step || h_abs == 0.0 {
                    if let Some(component) = last_nonfinite {
                        return Err(OdeError::NonFinite {
                            t,
                            h: h_abs * dir,
                            component,
                        });
                    }
                    return Err(OdeError::StepSizeUnderflow { t, h: h_abs * dir });
                }
                nstep += 1;
                let mut t_new = t + h_abs * dir;
                if dir * (t_new - t_end) > 0.0 {
                    t_new = t_end;
                    change_d(&mut d, order, (t_new - t).abs() / h_abs);
                    n_equal_steps = 0;
                    lu = None;
                }
                let h = t_new - t;
                h_abs = h.abs();
                // The last, shortened step may be below h_min.
                min_step = min_step.min(h_abs);

                let mut y_predict = d[0];
                for dj in d.iter().take(order + 1).skip(1) {
                    y_predict += dj;
                }
                let scale = tol.atol + tol.rtol.component_mul(&y_predict.abs());
                let mut psi = SVector::<f64, N>::zeros();
                for j in 1..=order {
                    psi += d[j] * gamma[j];
                }
                psi /= alpha[order];
                let c = h / alpha[order];

                let (converged, n_iter, y_try, d_try) = loop {
                    if lu.is_none() {
                        run.stats.lu_decompositions += 1;
                        lu = Lu::new(id - jac * c);
                    }
                    // A singular Newton matrix counts as a failed iteration.
                    let lu_ref = lu.as_ref();
                    // Simplified Newton.
                    let mut y = y_predict;
                    let mut dd = SVector::<f64, N>::zeros();
                    let mut dy_norm_old: Option<f64> = None;
                    let mut converged = false;
                    let mut k_done = 0;
                    for k in 0..NEWTON_MAXITER {
                        k_done = k + 1;
                        let f = system.rhs(t_new, &y);
                        run.stats.rhs_evaluations += 1;
                        if let Some(i) = first_non_finite(&f) {
                            last_nonfinite = Some(i);
                            break;
                        }
                        let Some(dy) = lu_ref.map(|l| l.solve(&(f * c - psi - dd))) else {
                            break;
                        };
                        let dy_norm = rms_scaled(&dy, &scale);
                        if !dy_norm.is_finite() {
                            break;
                        }
                        let rate = dy_norm_old.map(|old| dy_norm / old);
                        if let Some(rate) = rate {
                            if rate >= 1.0
                                || rate.powi((NEWTON_MAXITER - k) as i32) / (1.0 - rate) * dy_norm
                                    > newton_tol
                            {
                                break;
                            }
                        }
                        y += dy;
                        dd += dy;
                        if dy_norm == 0.0
                            || rate.is_some_and(|r| r / (1.0 - r) * dy_norm < newton_tol)
                        {
                            converged = true;
                            break;
                        }
                        dy_norm_old = Some(dy_norm);
                    }
                    if converged || current_jac {
                        break (converged, k_done, y, dd);
                    }
                    jac = Self::jacobian(system, t_new, &y_predict, None, &mut run.stats);
                    current_jac = true;
                    lu = None;
                };

                if !converged {
                    h_abs *= 0.5;
                    change_d(&mut d, order, 0.5);
                    n_equal_steps = 0;
                    lu = None;
                    run.stats.rejected_steps += 1;
                    continue;
                }
                let safety = 0.9 * (2.0 * NEWTON_MAXITER as f64 + 1.0)
                    / (2.0 * NEWTON_MAXITER as f64 + n_iter as f64);
                let scale = tol.atol + tol.rtol.component_mul(&y_try.abs());
                let error_norm = rms_scaled(&(d_try * error_const[order]), &scale);
                if error_norm > 1.0 {
                    let factor =
                        MIN_FACTOR.max(safety * error_norm.powf(-1.0 / (order as f64 + 1.0)));
                    h_abs *= factor;
                    change_d(&mut d, order, factor);
                    n_equal_steps = 0;
                    lu = None;
                    run.stats.rejected_steps += 1;
                    continue;
                }
                break (t_new, y_try, d_try, h, safety, error_norm, scale);
            };

            // ---- accepted ----
            n_equal_steps += 1;
            if let Some(component) = first_non_finite(&y_new) {
                return Err(OdeError::NonFinite { t, h, component });
            }
            // D[0] is y at the start of the step (rescaling the differences leaves it unchanged).
            let y_start = d[0];
            d[order + 2] = d_corr - d[order + 1];
            d[order + 1] = d_corr;
            for i in (0..=order).rev() {
                let next = d[i + 1];
                d[i] += next;
            }
            let last = t_new == t_end;
            let step = DenseStep {
                t_start: t,
                t_end: t_new,
                y_start,
                y_end: y_new,
                interp: Interpolant::Bdf {
                    t_new,
                    h,
                    order,
                    d: &d[..=order],
                },
            };
            if let Some(solution) = run.accept(&step, h)? {
                return Ok(solution);
            }
            t = t_new;
            if last {
                return Ok(run.reached_end(t, y_new));
            }

            // ---- order and step size for the next step ----
            if n_equal_steps < order + 1 {
                continue;
            }
            let error_m_norm = if order > 1 {
                rms_scaled(&(d[order] * error_const[order - 1]), &scale)
            } else {
                f64::INFINITY
            };
            let error_p_norm = if order < max_order {
                rms_scaled(&(d[order + 2] * error_const[order + 1]), &scale)
            } else {
                f64::INFINITY
            };
            let norms = [error_m_norm, error_norm, error_p_norm];
            let mut best = 1usize;
            let mut best_factor = f64::NEG_INFINITY;
            for (i, e) in norms.iter().enumerate() {
                let f = if *e == 0.0 {
                    f64::INFINITY
                } else {
                    e.powf(-1.0 / (order + i) as f64)
                };
                if f > best_factor {
                    best_factor = f;
                    best = i;
                }
            }
            order = order + best - 1;
            let factor = MAX_FACTOR.min(safety * best_factor);
            h_abs *= factor;
            change_d(&mut d, order, factor);
            n_equal_steps = 0;
            lu = None;
        }
    }
}
