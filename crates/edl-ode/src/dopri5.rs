//! Dormand–Prince 5(4) exactly as in Hairer's DOPRI5.
//!
//! Method: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comp.
//! Appl. Math. 6 (1980) 19-26; the code follows E. Hairer's Fortran DOPRI5 (version of
//! 2004, distributed with Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., section II.5):
//!
//! - 7 stages with FSAL (`k7 = f(t + h, y1)` is the next step's `k1`): 6 evaluations per step;
//! - error `err = sqrt(1/N Σ (e_i / sk_i)²)`, `e = h Σ ê_j k_j` (the difference of the embedded
//!   4th-order solution), `sk_i = atol_i + rtol_i · max(|y0_i|, |y1_i|)`;
//! - step-size control with Lund stabilisation (a PI controller): `fac11 = err^(0.2 − 0.75 β)`,
//!   `fac = fac11 / facold^β`, bounded to `[1/fac2, 1/fac1]` after division by `safe`, and
//!   `h_new = h / fac`, with β = 0.04, fac1 = 0.2, fac2 = 10, safe = 0.9; `facold = max(err, 1e-4)`
//!   after an accepted step; after a rejection `h_new = h / min(1/fac1, fac11/safe)` and the next
//!   accepted step may not grow;
//! - the last step is stretched to hit `t_end` when `t + 1.01 h` passes it;
//! - initial step by Hairer's `HINIT` with `iord = 5` (see `common::initial_step`);
//! - continuous extension CONTD5 (Dormand & Prince's 4th-order dense output, Shampine's
//!   coefficients `d_j` as in DOPRI5), built only for the steps whose dense output is used
//!   (no extra RHS evaluation either way).
//!
//! Deliberate differences in arithmetic, all for the latency of a step (see `common`; the
//! counts and the solution of Hairer's Arenstorf runs are reproduced, tests/dopri5.rs):
//! the factor `facold^β / err^expo1` by which `h` is multiplied is evaluated as
//! `facold^β · N^(expo1/2) · S^(−expo1/2)` from the error sum `S = N err²` by a table-driven
//! power (`power`, a few ulp) instead of two `powf` and two divisions, with `h` and the
//! constant factor folded into the power's scale and the clamp to `[fac1, fac2]` taken as a
//! predicted branch (`common::clamped_step`); the error weights
//! `h / sk_i` are formed while the last stage is evaluated; the stage sums add the newest
//! derivative last, and the first stage forms `k1 · a21` before `h` is known.
//!
//! Counting: `rhs_evaluations = 1 (k1) + 1 (HINIT) + 6 per attempted step`, which is Hairer's
//! `NFCN` (`2 + 6·NSTEP`). Hairer's `NREJCT` skips rejections before the first accepted step;
//! [`crate::Stats::rejected_steps`] counts all of them. The stiffness test of DOPRI5 is not
//! implemented (it only prints a warning there).
//!
//! Shared with the other methods (`skeleton`): the set-up, the event handling and observer
//! call of each accepted step, the result; shared with DOP853 (`skeleton::RkSteps`): the budget
//! checks, the stretched last step and the bookkeeping around the new step size. Its own: the
//! stages with FSAL, the error norm and the PI factor, each written for the latency of a
//! Dopri5 step.

use core::cell::OnceCell;

use nalgebra::SVector;

use crate::common::{clamped_step, find_non_finite, sum_of_squares};
use crate::dense::{DenseStep, Interpolant};
use crate::event::EventSet;
use crate::options::Tolerances;
use crate::options::{OdeSystem, Options};
use crate::power::dopri5_powers;
use crate::skeleton::{RkSteps, adaptive_setup, empty_solution};
use crate::stats::Solution;
use crate::{OdeError, Solver};

const C2: f64 = 0.2;
const C3: f64 = 0.3;
const C4: f64 = 0.8;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 0.2;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

const BETA: f64 = 0.04;
const FAC1: f64 = 0.2;
const FAC2: f64 = 10.0;
const SAFE: f64 = 0.9;

/// The stages of one accepted step, from which CONTD5's coefficients are built on first use.
pub(crate) struct Dopri5Dense<'a, const N: usize> {
    pub(crate) h: f64,
    y: &'a SVector<f64, N>,
    y1: &'a SVector<f64, N>,
    /// k1, k3, k4, k5, k6, k7.
    k: [&'a SVector<f64, N>; 6],
    cont: OnceCell<[SVector<f64, N>; 5]>,
}

impl<const N: usize> core::fmt::Debug for Dopri5Dense<'_, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Dopri5Dense")
            .field("h", &self.h)
            .field("built", &self.cont.get().is_some())
            .finish()
    }
}

/// r1..r5 of CONTD5 from the step `h`, its start and end states and k1, k3, k4, k5, k6, k7.
fn contd5_coefficients<const N: usize>(
    h: f64,
    y: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    [k1, k3, k4, k5, k6, k7]: [&SVector<f64, N>; 6],
) -> [SVector<f64, N>; 5] {
    let ydiff = y1 - y;
    let bspl = k1 * h - ydiff;
    [
        *y,
        ydiff,
        bspl,
        ydiff - k7 * h - bspl,
        (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
    ]
}

impl<const N: usize> Dopri5Dense<'_, N> {
    /// r1..r5 of CONTD5.
    pub(crate) fn coefficients(&self) -> &[SVector<f64, N>; 5] {
        self.cont
            .get_or_init(|| contd5_coefficients(self.h, self.y, self.y1, self.k))
    }

    /// The same stages, owned.
    pub(crate) fn to_owned(&self) -> Dopri5Stages<N> {
        Dopri5Stages {
            h: self.h,
            y: *self.y,
            y1: *self.y1,
            k: self.k.map(|k| *k),
            cont: OnceCell::new(),
        }
    }
}

/// [`Dopri5Dense`] owned: a step kept past the observer's call ([`crate::StoredStep`]).
#[derive(Clone, Debug)]
pub(crate) struct Dopri5Stages<const N: usize> {
    pub(crate) h: f64,
    y: SVector<f64, N>,
    y1: SVector<f64, N>,
    k: [SVector<f64, N>; 6],
    cont: OnceCell<[SVector<f64, N>; 5]>,
}

impl<const N: usize> Dopri5Stages<N> {
    /// Takes the stages of `dense` in place of these (no temporary copy of the whole set).
    pub(crate) fn assign(&mut self, dense: &Dopri5Dense<'_, N>) {
        self.h = dense.h;
        self.y = *dense.y;
        self.y1 = *dense.y1;
        for (kept, k) in self.k.iter_mut().zip(dense.k) {
            *kept = *k;
        }
        self.cont.take();
    }

    /// r1..r5 of CONTD5.
    pub(crate) fn coefficients(&self) -> &[SVector<f64, N>; 5] {
        self.cont.get_or_init(|| {
            let [k1, k3, k4, k5, k6, k7] = &self.k;
            contd5_coefficients(self.h, &self.y, &self.y1, [k1, k3, k4, k5, k6, k7])
        })
    }
}

/// Hairer's DOPRI5: explicit Runge–Kutta 5(4) of Dormand & Prince with 4th-order dense output.
/// See the module docs of the source for the exact algorithm and counting conventions.
///
/// Decay `y' = −2y` from `y(0) = 1`, forwards to `t = 3` and back again (`y = e^(−2t)`), at
/// `rtol = 1e-9`, `atol = 1e-12`: within 1e-8 (relative) of the closed form both ways (the
/// global error, about 1e-9 here, grows with the length of the run).
///
/// ```
/// use edl_ode::{Dopri5, NoEvents, Options, Solver};
/// use nalgebra::Vector1;
///
/// let decay = |_t: f64, y: &Vector1<f64>| y * -2.0;
/// let mut solver = Dopri5::new(Options::new(1e-9, 1e-12));
/// let y0 = Vector1::new(1.0);
/// let fwd = solver.integrate(&decay, 0.0, y0, 3.0, &NoEvents, |_| {}).unwrap();
/// let exact = (-6.0_f64).exp();
/// assert!(((fwd.y[0] - exact) / exact).abs() < 1e-8);
/// let back = solver.integrate(&decay, 3.0, fwd.y, 0.0, &NoEvents, |_| {}).unwrap();
/// assert!((back.y[0] - 1.0).abs() < 1e-8);
/// // Hairer's count: one evaluation for f(t0), one for the initial step, six per step.
/// assert_eq!(fwd.stats.rhs_evaluations, 2 + 6 * fwd.stats.steps());
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Dopri5<const N: usize> {
    options: Options<N>,
}

impl<const N: usize> Dopri5<N> {
    /// A solver with the given options (validated when `integrate` is called).
    pub fn new(options: Options<N>) -> Self {
        Self { options }
    }

    /// The options.
    pub fn options(&self) -> &Options<N> {
        &self.options
    }
}

impl<const N: usize> Solver<N> for Dopri5<N> {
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
        let Some((posneg, hmax)) = adaptive_setup(opt, t0, &y0, t_end)? else {
            return Ok(empty_solution(t0, y0));
        };
        let tol = &opt.tolerances;
        // Step-size control, written for latency (see `common`). With S = Σ (e_i / sk_i)² and
        // err = sqrt(S / N), Hairer's new step after an accepted step,
        //   h / max(1/fac2, min(1/fac1, err^expo1 / facold^β / safe)),
        // is identically h · clamp(c_accept · S^(−expo1/2), fac1, fac2) with
        // c_accept = safe · N^(expo1/2) · facold^β, and after a rejection
        //   h / min(1/fac1, err^expo1 / safe) = h · max(fac1, c_reject · S^(−expo1/2)),
        // c_reject = safe · N^(expo1/2). Between the error sum S and the next step there are
        // then one table-driven power (`power`, about 30 cycles, with c_accept · h as its
        // scale) and the clamp, a predicted branch: no square root, no division, no library
        // call (Hairer: two powers and two divisions, about 150 cycles). facold^β =
        // max(S/N, 1e-8)^(β/2) is needed only one step later and is computed off that path (by
        // the same kind of table). Equal to
        // Hairer's arithmetic to a few ulp; the counts and the solutions of Hairer's runs are
        // reproduced (tests/dopri5.rs, Stats snapshots).
        let expo1 = 0.2 - BETA * 0.75;
        let (power, power_beta) = dopri5_powers(expo1, BETA);
        let c_reject = SAFE * (N as f64).powf(0.5 * expo1);
        let mut c_accept = c_reject * 1.0e-4_f64.powf(BETA);

        let (mut run, mut k1, mut steps) = RkSteps::start(
            system, opt, events, observer, t0, &y0, t_end, posneg, hmax, 5,
        )?;
        let mut t = t0;
        let mut y = y0;

        loop {
            let h = steps.begin(opt, t)?;

            // Each stage adds the newest derivative last, so that only one multiply-add waits
            // for the previous RHS (shorter dependency chain; the same sums to rounding). In the
            // first stage k1 · a21 is formed before h is known (k1 is the previous step's k7).
            let y1 = y + (k1 * A21) * h;
            let k2 = system.rhs(t + C2 * h, &y1);
            let y1 = (y + k1 * (h * A31)) + k2 * (h * A32);
            let k3 = system.rhs(t + C3 * h, &y1);
            let y1 = (y + (k1 * A41 + k2 * A42) * h) + k3 * (h * A43);
            let k4 = system.rhs(t + C4 * h, &y1);
            let y1 = (y + (k1 * A51 + k2 * A52 + k3 * A53) * h) + k4 * (h * A54);
            let k5 = system.rhs(t + C5 * h, &y1);
            let ysti = (y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64) * h) + k5 * (h * A65);
            let tph = t + h;
            let k6 = system.rhs(tph, &ysti);
            let y1 = (y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75) * h) + k6 * (h * A76);

            // Error estimate e_i / sk_i = (Σ_j ê_j k_j)_i · w_i with the weights w_i = h / sk_i:
            // they need y1 but not k7, so the division is done while k7 = f(t + h, y1) is being
            // evaluated and only the k7 term and two products wait for k7. The sum over j is
            // Hairer's, in his order: it cancels (Σ_j ê_j = 0), and a different rounding of its
            // terms would perturb the step sizes far more than the rounding of h / sk does.
            let mut w = SVector::<f64, N>::zeros();
            for i in 0..N {
                let sk = tol.atol[i] + tol.rtol[i] * y[i].abs().max(y1[i].abs());
                w[i] = h / sk;
            }
            let k7 = system.rhs(tph, &y1);
            run.stats.rhs_evaluations += 6;
            let mut scaled = SVector::<f64, N>::zeros();
            for i in 0..N {
                scaled[i] =
                    (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
                        * w[i];
            }
            let mut sum = sum_of_squares(&scaled);
            if !sum.is_finite() {
                // h / sk_i overflowed (atol_i = 0 and a tiny state), or a value is not finite:
                // Hairer's order of operations decides.
                sum = error_sum_hairer(h, &y, &y1, [&k1, &k3, &k4, &k5, &k6, &k7], tol);
                if !sum.is_finite() {
                    let component = find_non_finite(&[&y1, &k7, &ysti, &k6, &k5, &k4, &k3, &k2]);
                    return Err(OdeError::NonFinite { t, h, component });
                }
            }
            // The accept test on err itself, as Hairer's (off the critical path: a branch).
            let err = (sum / N as f64).sqrt();

            if err <= 1.0 {
                let h_new = clamped_step(h, power.scaled(sum, c_accept * h), FAC1, FAC2);
                // facold^β with facold = max(err, 1e-4), for the next step.
                let err2 = sum / N as f64;
                c_accept = power_beta.scaled(if err2 > 1.0e-8 { err2 } else { 1.0e-8 }, c_reject);
                // Dense output coefficients: built on first use only.
                let dense = Dopri5Dense {
                    h,
                    y: &y,
                    y1: &y1,
                    k: [&k1, &k3, &k4, &k5, &k6, &k7],
                    cont: OnceCell::new(),
                };
                let t_new = steps.step_end(tph);
                let step = DenseStep {
                    t_start: t,
                    t_end: t_new,
                    y_start: y,
                    y_end: y1,
                    interp: Interpolant::Dopri5(&dense),
                };
                if let Some(solution) = run.accept(&step, h)? {
                    return Ok(solution);
                }
                k1 = k7;
                y = y1;
                t = t_new;
                if steps.last() {
                    return Ok(run.reached_end(t, y));
                }
                steps.accepted(h_new);
            } else {
                steps.rejected(power.scaled(sum, c_reject), FAC1, &mut run.stats);
            }
        }
    }
}

/// `Σ (e_i / sk_i)²` with `e_i = h Σ_j ê_j k_j`, in the order of Hairer's code (the fallback of
/// the fast form `(Σ_j ê_j k_j)_i · (h / sk_i)` when that is not finite).
#[cold]
#[inline(never)]
fn error_sum_hairer<const N: usize>(
    h: f64,
    y: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    [k1, k3, k4, k5, k6, k7]: [&SVector<f64, N>; 6],
    tol: &Tolerances<N>,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let e = (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]) * h;
        let sk = tol.atol[i] + tol.rtol[i] * y[i].abs().max(y1[i].abs());
        sum += (e / sk) * (e / sk);
    }
    sum
}
