//! Work limits of one integration: `max_steps` and the wall-clock `deadline`, for every method.
//!
//! A deadline far away must change nothing (the same steps, evaluations and result, bit for
//! bit); one already passed must end the integration before the first step; the step limit
//! must fire at exactly `max_steps` attempted steps.

mod common;

use std::time::{Duration, Instant};

use common::{ARENSTORF_T, Arenstorf, arenstorf_y0};
use edl_ode::{
    Bdf, DEADLINE_CHECK_INTERVAL, Dop853, Dopri5, NoEvents, OdeError, Options, Rk4, Solution,
    Solver,
};
use nalgebra::SVector;

fn arenstorf<S: Solver<4>>(mut solver: S) -> Result<Solution<4>, OdeError> {
    solver.integrate(
        &Arenstorf,
        0.0,
        arenstorf_y0(),
        ARENSTORF_T,
        &NoEvents,
        |_| {},
    )
}

fn far() -> Instant {
    Instant::now() + Duration::from_secs(3600)
}

fn passed() -> Instant {
    Instant::now()
}

#[test]
fn a_far_deadline_changes_nothing() {
    let o = Options::new(1e-7, 1e-7);
    let pairs = [
        (
            arenstorf(Dopri5::new(o)).unwrap(),
            arenstorf(Dopri5::new(o.with_deadline(far()))).unwrap(),
        ),
        (
            arenstorf(Dop853::new(o)).unwrap(),
            arenstorf(Dop853::new(o.with_deadline(far()))).unwrap(),
        ),
        (
            arenstorf(Rk4::new(1e-3)).unwrap(),
            arenstorf(Rk4::new(1e-3).with_deadline(far())).unwrap(),
        ),
    ];
    for (plain, with_deadline) in &pairs {
        assert_eq!(plain.stats, with_deadline.stats);
        assert_eq!(plain.y, with_deadline.y);
        assert!(plain.stats.steps() > DEADLINE_CHECK_INTERVAL as u64);
    }
}

#[test]
fn a_passed_deadline_stops_before_the_first_step() {
    let o = Options::new(1e-7, 1e-7).with_deadline(passed());
    for r in [
        arenstorf(Dopri5::new(o)),
        arenstorf(Dop853::new(o)),
        arenstorf(Rk4::new(1e-3).with_deadline(passed())),
    ] {
        match r {
            Err(OdeError::DeadlineExceeded { t, steps, .. }) => {
                assert_eq!(t, 0.0);
                assert_eq!(steps, 0);
            }
            other => panic!("expected DeadlineExceeded, got {other:?}"),
        }
    }
    // Bdf on a stiff linear decay.
    let stiff = |_t: f64, y: &SVector<f64, 1>| -> SVector<f64, 1> { -1e4 * y };
    let r = Bdf::new(Options::new(1e-6, 1e-9).with_deadline(passed())).integrate(
        &stiff,
        0.0,
        SVector::<f64, 1>::new(1.0),
        1.0,
        &NoEvents,
        |_| {},
    );
    assert!(
        matches!(r, Err(OdeError::DeadlineExceeded { steps: 0, .. })),
        "{r:?}"
    );
}

/// A deadline that passes during the integration ends it within the check interval.
#[test]
fn a_deadline_during_the_run_stops_it() {
    let o = Options::new(1e-12, 1e-12)
        .with_max_steps(usize::MAX)
        .with_deadline(Instant::now() + Duration::from_millis(5));
    let slow = |_t: f64, y: &SVector<f64, 4>| -> SVector<f64, 4> {
        // about 20 µs per evaluation
        let until = Instant::now() + Duration::from_micros(20);
        while Instant::now() < until {}
        SVector::<f64, 4>::new(y[2], y[3], -y[0], -y[1])
    };
    let y0 = SVector::<f64, 4>::new(1.0, 0.0, 0.0, 1.0);
    let r = Dopri5::new(o).integrate(&slow, 0.0, y0, 1e6, &NoEvents, |_| {});
    match r {
        Err(OdeError::DeadlineExceeded { t, steps, .. }) => {
            assert!(t > 0.0);
            assert!(steps > 0 && steps % DEADLINE_CHECK_INTERVAL == 0, "{steps}");
        }
        other => panic!("expected DeadlineExceeded, got {other:?}"),
    }
}

#[test]
fn the_step_limit_fires_at_max_steps() {
    for (r, n) in [
        (
            arenstorf(Dopri5::new(Options::new(1e-7, 1e-7).with_max_steps(10))),
            10,
        ),
        (
            arenstorf(Dop853::new(
                Options::new(1e-7, 1e-7)
                    .with_max_steps(10)
                    .with_deadline(far()),
            )),
            10,
        ),
        (arenstorf(Rk4::new(1e-3).with_max_steps(7)), 7),
    ] {
        match r {
            Err(OdeError::TooManySteps { max_steps, t, .. }) => {
                assert_eq!(max_steps, n);
                assert!(t > 0.0 && t < ARENSTORF_T);
            }
            other => panic!("expected TooManySteps, got {other:?}"),
        }
    }
}

#[test]
fn messages_have_at_most_six_significant_digits() {
    let e = OdeError::StepSizeUnderflow {
        t: 123.456_789_012_3,
        h: -1.234_567_89e-300,
    };
    assert_eq!(
        e.to_string(),
        "step size underflow at t = 123.457 s: the controller needs |h| = 1.23457e-300 s, below the smallest usable step"
    );
}
