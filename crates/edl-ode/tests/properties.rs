//! Properties of the integrators on random smooth problems (proptest).
//!
//! The problem: the damped rotation `y' = A y`, `A = [[−a, −ω], [ω, −a]]`, whose closed form is
//! `y(t) = e^(−a t) (cos(ω t) y0 + sin(ω t) J y0)` with `J = [[0, −1], [1, 0]]` (the complex
//! `z' = (−a + iω) z`), for random `a ∈ [0, 0.5]`, `ω ∈ [0.5, 3]`, `|y0| ∈ [0.5, 2]` at a random
//! phase and a random end time `T ∈ [1, 5]`. Properties and their tolerances:
//!
//! - **Rk4 order 4**: the error at `T` with `n = 100` and `n = 200` steps. For `z' = λz` the
//!   stability function is `R(λh) = e^(λh) (1 + c (λh)⁵ + O(h⁶))`, so the global error is
//!   `|z0| e^(−aT) T |c| |λ|⁵ h⁴ (1 + O(h))` and halving `h` divides it by `2⁴ = 16`; with
//!   `|λ| h ≤ 0.15` here the `O(h)` term keeps the ratio within [15, 17].
//! - **Dopri5/Dop853 step counts scale with the tolerance**: the controller keeps the local
//!   error estimate of order `q + 1` (`q = 4` for Dopri5's embedded formula, `q = 7` for the
//!   error estimate of DOP853) at the tolerance, so `h ∝ tol^(1/(q+1))` and the number of
//!   accepted steps grows as `tol^(−1/(q+1))`: between `tol = 1e-6` and `1e-11` by `10^(5/5) =
//!   10` (Dopri5) and `10^(5/8) ≈ 4.22` (Dop853), each within ±12 %. Asymptotic, so measured on
//!   long runs: 5 to 10 revolutions with little damping (`a ≤ 0.02`), 50 steps and more (on
//!   runs of a few steps the first and the last step blur the ratio).
//! - **Tolerance proportionality**: the global error at `T` is below `50 · tol · |y0|` (Dopri5,
//!   Dop853 at `tol = 1e-6` and `1e-10`); Dopri5's falls by at least `10³` between them (`∝ tol`
//!   gives `10⁴`). Dop853 on these short runs takes few, long steps and is often far more
//!   accurate than asked at `1e-6`, so only its bound is tested.
//! - **Dense output continuity**: the interpolant of every step, at its two ends, equals the
//!   step's end states (`y_start`, `y_end`) within `1e-13 · (1 + |y|)` (rounding only: every
//!   method's interpolant passes through both ends), for all four methods; so the dense output
//!   of consecutive steps joins without a jump.
//! - **Dense output accuracy**: at the middle of every step the interpolant of Dopri5 and Dop853
//!   (tol = 1e-9) is within `50 · tol · |y0|` of the closed form, the same bound as the step
//!   ends: the continuous extension is as accurate as the steps.
//!
//! 64 cases per property (set below), about a second in release.

use edl_ode::{Bdf, DenseStep, Dop853, Dopri5, NoEvents, OdeSystem, Options, Rk4, Solver};
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use proptest::prelude::*;

/// The damped rotation `y' = A y`.
#[derive(Clone, Copy, Debug)]
struct Spiral {
    a: f64,
    omega: f64,
}

impl Spiral {
    fn matrix(&self) -> Matrix2<f64> {
        Matrix2::new(-self.a, -self.omega, self.omega, -self.a)
    }

    /// `e^(tA) y0`.
    fn exact(&self, t: f64, y0: &Vector2<f64>) -> Vector2<f64> {
        let (s, c) = (self.omega * t).sin_cos();
        let jy = Vector2::new(-y0[1], y0[0]);
        (y0 * c + jy * s) * (-self.a * t).exp()
    }
}

impl OdeSystem<2> for Spiral {
    fn rhs(&self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        self.matrix() * y
    }
    fn jacobian(&self, _t: f64, _y: &SVector<f64, 2>) -> Option<SMatrix<f64, 2, 2>> {
        Some(self.matrix())
    }
}

/// A random problem: the system, `y0` and `T`.
fn problem() -> impl Strategy<Value = (Spiral, Vector2<f64>, f64)> {
    (
        0.0..0.5_f64,
        0.5..3.0_f64,
        0.5..2.0_f64,
        0.0..std::f64::consts::TAU,
        1.0..5.0_f64,
    )
        .prop_map(|(a, omega, r, phase, t_end)| {
            let y0 = Vector2::new(r * phase.cos(), r * phase.sin());
            (Spiral { a, omega }, y0, t_end)
        })
}

/// `(error at T, accepted steps)` of one integration.
fn run<S: Solver<2>>(
    mut solver: S,
    sys: &Spiral,
    y0: &Vector2<f64>,
    t_end: f64,
    mut observer: impl FnMut(&DenseStep<'_, 2>),
) -> (f64, u64) {
    let sol = solver
        .integrate(sys, 0.0, *y0, t_end, &NoEvents, |s| observer(s))
        .expect("a smooth linear problem integrates");
    assert_eq!(sol.t, t_end);
    (
        (sol.y - sys.exact(t_end, y0)).norm(),
        sol.stats.accepted_steps,
    )
}

/// `|interpolate(t_start) − y_start|` and `|interpolate(t_end) − y_end|`, relative to `1 + |y|`,
/// the largest over the steps of a run.
fn end_mismatch(step: &DenseStep<'_, 2>) -> f64 {
    let a =
        (step.interpolate(step.t_start()) - step.y_start()).norm() / (1.0 + step.y_start().norm());
    let b = (step.interpolate(step.t_end()) - step.y_end()).norm() / (1.0 + step.y_end().norm());
    a.max(b)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rk4_error_falls_by_16_when_the_step_halves((sys, y0, t_end) in problem()) {
        let e1 = run(Rk4::new(t_end / 100.0), &sys, &y0, t_end, |_| {}).0;
        let e2 = run(Rk4::new(t_end / 200.0), &sys, &y0, t_end, |_| {}).0;
        let ratio = e1 / e2;
        prop_assert!((15.0..17.0).contains(&ratio), "ratio {ratio} (errors {e1:e}, {e2:e})");
    }

    #[test]
    fn adaptive_step_counts_scale_as_tol_to_the_minus_one_over_q_plus_1(
        a in 0.0..0.02_f64,
        omega in 0.5..3.0_f64,
        revolutions in 5.0..10.0_f64,
        phase in 0.0..std::f64::consts::TAU,
    ) {
        let sys = Spiral { a, omega };
        let y0 = Vector2::new(phase.cos(), phase.sin());
        let t_end = revolutions * std::f64::consts::TAU / omega;
        let opts = |tol: f64| Options::new(tol, tol);
        let (_, n5_loose) = run(Dopri5::new(opts(1e-6)), &sys, &y0, t_end, |_| {});
        let (_, n5_tight) = run(Dopri5::new(opts(1e-11)), &sys, &y0, t_end, |_| {});
        let (_, n8_loose) = run(Dop853::new(opts(1e-6)), &sys, &y0, t_end, |_| {});
        let (_, n8_tight) = run(Dop853::new(opts(1e-11)), &sys, &y0, t_end, |_| {});
        let r5 = n5_tight as f64 / n5_loose as f64;
        let r8 = n8_tight as f64 / n8_loose as f64;
        prop_assert!((r5 / 10.0 - 1.0).abs() < 0.12, "Dopri5 {n5_loose} -> {n5_tight} steps");
        let expected8 = 10f64.powf(5.0 / 8.0);
        prop_assert!((r8 / expected8 - 1.0).abs() < 0.12, "Dop853 {n8_loose} -> {n8_tight} steps");
    }

    #[test]
    fn adaptive_global_error_is_proportional_to_the_tolerance((sys, y0, t_end) in problem()) {
        let scale = y0.norm();
        for dop853 in [false, true] {
            let err = |tol: f64| {
                let opts = Options::new(tol, tol);
                if dop853 {
                    run(Dop853::new(opts), &sys, &y0, t_end, |_| {}).0
                } else {
                    run(Dopri5::new(opts), &sys, &y0, t_end, |_| {}).0
                }
            };
            let (loose, tight) = (err(1e-6), err(1e-10));
            prop_assert!(loose < 50.0 * 1e-6 * scale, "dop853 {dop853}: {loose:e} at 1e-6");
            prop_assert!(tight < 50.0 * 1e-10 * scale, "dop853 {dop853}: {tight:e} at 1e-10");
            if !dop853 {
                prop_assert!(loose / tight > 1e3, "Dopri5: {loose:e} / {tight:e}");
            }
        }
    }

    #[test]
    fn dense_output_passes_through_both_ends_of_every_step((sys, y0, t_end) in problem()) {
        let opts = Options::new(1e-8, 1e-8);
        let mut worst = [0.0_f64; 4];
        run(Dopri5::new(opts), &sys, &y0, t_end, |s| worst[0] = worst[0].max(end_mismatch(s)));
        run(Dop853::new(opts), &sys, &y0, t_end, |s| worst[1] = worst[1].max(end_mismatch(s)));
        run(Rk4::new(t_end / 50.0), &sys, &y0, t_end, |s| worst[2] = worst[2].max(end_mismatch(s)));
        run(Bdf::new(opts), &sys, &y0, t_end, |s| worst[3] = worst[3].max(end_mismatch(s)));
        for (name, w) in ["Dopri5", "Dop853", "Rk4", "Bdf"].iter().zip(worst) {
            prop_assert!(w <= 1e-13, "{name}: relative jump {w:e} at a step end");
        }
    }

    #[test]
    fn dense_output_between_steps_is_as_accurate_as_the_steps((sys, y0, t_end) in problem()) {
        let tol = 1e-9;
        let bound = 50.0 * tol * y0.norm();
        for dop853 in [false, true] {
            let mut worst = 0.0_f64;
            let mut observe = |s: &DenseStep<'_, 2>| {
                let t = 0.5 * (s.t_start() + s.t_end());
                worst = worst.max((s.interpolate(t) - sys.exact(t, &y0)).norm());
            };
            let opts = Options::new(tol, tol);
            if dop853 {
                run(Dop853::new(opts), &sys, &y0, t_end, &mut observe);
            } else {
                run(Dopri5::new(opts), &sys, &y0, t_end, &mut observe);
            }
            prop_assert!(worst < bound, "dop853 {dop853}: midpoint error {worst:e} > {bound:e}");
        }
    }
}
