//! Convergence order of each method's continuous extension, measured on single steps.
//!
//! One step of size h from the exact initial value of the harmonic oscillator; the error of the
//! interpolant inside the step is max over θ ∈ {0.1, ..., 0.9} of |u(t0 + θh) − y(t0 + θh)|.
//! A continuous extension of order p has a local error O(h^(p+1)), so halving h divides the error
//! by 2^(p+1). Expected p: Dopri5 4, Dop853 7, Rk4 (cubic Hermite) 3.

mod common;

use common::Harmonic;
use edl_ode::{Dop853, Dopri5, NoEvents, Options, Rk4, Solver};
use nalgebra::Vector2;

fn exact(t: f64) -> Vector2<f64> {
    Vector2::new(t.cos(), -t.sin())
}

fn one_step_interpolation_error<S: Solver<2>>(mut solver: S, h: f64) -> f64 {
    let t0 = 0.3;
    let mut err: f64 = 0.0;
    let mut steps = 0;
    let sol = solver
        .integrate(&Harmonic, t0, exact(t0), t0 + h, &NoEvents, |s| {
            steps += 1;
            for i in 1..10 {
                let t = s.t_start() + 0.1 * f64::from(i) * (s.t_end() - s.t_start());
                err = err.max((s.interpolate(t) - exact(t)).amax());
            }
        })
        .unwrap();
    assert_eq!(steps, 1, "a single step");
    assert_eq!(sol.stats.accepted_steps, 1);
    err
}

fn measured_order(make: impl Fn(f64) -> f64, h0: f64) -> Vec<f64> {
    let errs: Vec<f64> = (0..4).map(|k| make(h0 / 2f64.powi(k))).collect();
    println!("errors {errs:?}");
    errs.windows(2)
        .map(|w| (w[0] / w[1]).log2() - 1.0)
        .collect()
}

fn fixed(h: f64) -> Options<2> {
    // A loose tolerance so that the given step is accepted as is.
    Options::new(1.0, 1.0).with_h_initial(h)
}

#[test]
fn dopri5_dense_output_is_4th_order() {
    let p = measured_order(
        |h| one_step_interpolation_error(Dopri5::new(fixed(h)), h),
        0.8,
    );
    println!("Dopri5 dense output order {p:?}");
    for q in p {
        assert!((3.7..4.4).contains(&q), "{q}");
    }
}

#[test]
fn dop853_dense_output_is_7th_order() {
    let p = measured_order(
        |h| one_step_interpolation_error(Dop853::new(fixed(h)), h),
        1.6,
    );
    println!("Dop853 dense output order {p:?}");
    for q in p {
        assert!((6.6..7.6).contains(&q), "{q}");
    }
}

#[test]
fn rk4_dense_output_is_3rd_order() {
    let p = measured_order(|h| one_step_interpolation_error(Rk4::new(h), h), 0.2);
    println!("Rk4 dense output order {p:?}");
    for q in p {
        assert!((2.7..3.4).contains(&q), "{q}");
    }
}

/// Rk4's global error is 4th order, and its last step is shortened to end exactly at t_end.
#[test]
fn rk4_global_order_and_last_step() {
    let mut errs = Vec::new();
    for h in [0.1, 0.05, 0.025] {
        let mut last_end = 0.0;
        let sol = Rk4::new(h)
            .integrate(&Harmonic, 0.0, exact(0.0), 10.01, &NoEvents, |s| {
                last_end = s.t_end()
            })
            .unwrap();
        assert_eq!(sol.t, 10.01);
        assert_eq!(last_end, 10.01);
        assert_eq!(sol.stats.accepted_steps, (10.01f64 / h).ceil() as u64);
        assert_eq!(sol.stats.rhs_evaluations, 1 + 4 * sol.stats.accepted_steps);
        errs.push((sol.y - exact(10.01)).amax());
    }
    println!("Rk4 global errors {errs:?}");
    for w in errs.windows(2) {
        let q = (w[0] / w[1]).log2();
        assert!((3.8..4.2).contains(&q), "{q}");
    }
}

/// Every accepted step of `solver` on the oscillator over [0, 6]: the stored copy
/// (`DenseStep::store`) gives the live step's span and the same interpolated values, bit for
/// bit, at 11 points of the step, and keeps giving them after the next step replaced the
/// solver's work arrays.
fn stored_steps_equal_live_ones<S: Solver<2>>(mut solver: S) -> usize {
    let mut previous: Option<(edl_ode::StoredStep<2>, Vec<Vector2<f64>>)> = None;
    let mut checked = 0;
    let points = |t0: f64, t1: f64| (0..=10).map(move |i| t0 + 0.1 * f64::from(i) * (t1 - t0));
    solver
        .integrate(&Harmonic, 0.0, exact(0.0), 6.0, &NoEvents, |s| {
            if let Some((stored, values)) = &previous {
                let again: Vec<_> = points(stored.t_start(), stored.t_end())
                    .map(|t| stored.interpolate(t))
                    .collect();
                assert_eq!(&again, values, "a stored step changed after the next step");
                checked += 1;
            }
            let stored = s.store();
            assert_eq!((stored.t_start(), stored.t_end()), (s.t_start(), s.t_end()));
            let live: Vec<_> = points(s.t_start(), s.t_end())
                .map(|t| s.interpolate(t))
                .collect();
            let kept: Vec<_> = points(s.t_start(), s.t_end())
                .map(|t| stored.interpolate(t))
                .collect();
            assert_eq!(live, kept);
            previous = Some((stored, live));
        })
        .unwrap();
    checked
}

#[test]
fn stored_steps_interpolate_as_the_live_steps() {
    let opts = || Options::new(1e-8, 1e-10);
    let counts = [
        stored_steps_equal_live_ones(Dopri5::new(opts())),
        stored_steps_equal_live_ones(Dop853::new(opts())),
        stored_steps_equal_live_ones(Rk4::new(0.05)),
        stored_steps_equal_live_ones(edl_ode::Bdf::new(opts())),
    ];
    println!("steps checked after their successor: {counts:?}");
    assert!(counts.iter().all(|&n| n >= 10), "{counts:?}");
}

/// `store_into` keeps, in place, the same step as `store`.
#[test]
fn a_step_stored_in_place_equals_a_stored_copy() {
    for solver in 0..2 {
        let mut slot = None;
        let mut steps = 0;
        let mut check = |s: &edl_ode::DenseStep<'_, 2>| {
            s.store_into(&mut slot);
            let (kept, copy) = (slot.as_ref().unwrap(), s.store());
            for i in 0..=4 {
                let t = s.t_start() + 0.25 * f64::from(i) * (s.t_end() - s.t_start());
                assert_eq!(kept.interpolate(t), copy.interpolate(t));
            }
            assert_eq!(
                (kept.t_start(), kept.t_end()),
                (copy.t_start(), copy.t_end())
            );
            steps += 1;
        };
        let opts = Options::new(1e-8, 1e-10);
        if solver == 0 {
            Dopri5::new(opts).integrate(&Harmonic, 0.0, exact(0.0), 3.0, &NoEvents, &mut check)
        } else {
            Dop853::new(opts).integrate(&Harmonic, 0.0, exact(0.0), 3.0, &NoEvents, &mut check)
        }
        .unwrap();
        assert!(steps > 5, "{steps}");
    }
}
