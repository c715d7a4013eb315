//! Event detection and location on the dense output, for every explicit method.

mod common;

use std::f64::consts::PI;

use common::Harmonic;
use edl_ode::{
    Direction, Dop853, Dopri5, EventAction, EventSet, NoEvents, OdeSystem, Options, Rk4, Solver,
    StopReason,
};
use nalgebra::{SVector, Vector2};

/// Free fall y'' = −g from 100 m at rest: height 100 − g t²/2 (a polynomial the dense outputs of
/// Dopri5 and Dop853 reproduce exactly, so the event time is limited by the root finder only).
struct FreeFall;
const G: f64 = 9.81;

impl OdeSystem<2> for FreeFall {
    fn rhs(&self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Vector2::new(y[1], -G)
    }
}

/// g = height, falling, stop.
struct Ground;
impl EventSet<2> for Ground {
    fn len(&self) -> usize {
        1
    }
    fn value(&self, _i: usize, _t: f64, y: &SVector<f64, 2>) -> f64 {
        y[0]
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn action(&self, _i: usize) -> EventAction {
        EventAction::Stop
    }
}

/// Event 0: x = 0 either way, recorded; event 1: t = 5, rising, stop; event 2: v = 0 rising,
/// recorded; event 3: x = 2 (never reached), stop.
struct Several;
impl EventSet<2> for Several {
    fn len(&self) -> usize {
        4
    }
    fn value(&self, i: usize, t: f64, y: &SVector<f64, 2>) -> f64 {
        match i {
            0 => y[0],
            1 => t - 5.0,
            2 => y[1],
            _ => y[0] - 2.0,
        }
    }
    fn direction(&self, i: usize) -> Direction {
        match i {
            0 => Direction::Either,
            _ => Direction::Rising,
        }
    }
    fn action(&self, i: usize) -> EventAction {
        match i {
            0 | 2 => EventAction::Record,
            _ => EventAction::Stop,
        }
    }
}

fn check_free_fall<S: Solver<2>>(solver: &mut S, name: &str) {
    let t_exact = (2.0 * 100.0 / G).sqrt();
    let mut last_step_end = f64::NAN;
    let sol = solver
        .integrate(
            &FreeFall,
            0.0,
            Vector2::new(100.0, 0.0),
            100.0,
            &Ground,
            |s| last_step_end = s.t_end(),
        )
        .unwrap();
    let StopReason::Event(hit) = sol.stop else {
        panic!("{name}: no event")
    };
    assert_eq!(hit.index, 0);
    assert!(
        (hit.t - t_exact).abs() < 1e-10,
        "{name}: t = {} vs {t_exact}",
        hit.t
    );
    // The reported time is just past the crossing: the height is already <= 0.
    assert!(hit.y[0] <= 0.0 && hit.y[0] > -1e-8, "{name}: {}", hit.y[0]);
    assert_eq!(sol.t, hit.t);
    assert_eq!(sol.y, hit.y);
    // The observer saw the step cut at the event.
    assert_eq!(last_step_end, hit.t);
    assert!(sol.stats.root_iterations > 0);
    // Restarting from the event does not fire it again: bounce with the velocity reversed and
    // damped, and stop at the next impact.
    let y_restart = Vector2::new(hit.y[0].max(0.0), -0.5 * hit.y[1]);
    let sol2 = solver
        .integrate(&FreeFall, hit.t, y_restart, 100.0, &Ground, |_| {})
        .unwrap();
    let StopReason::Event(hit2) = sol2.stop else {
        panic!("{name}: no second impact")
    };
    let v0 = y_restart[1];
    let t2 = hit.t + 2.0 * v0 / G;
    assert!(
        (hit2.t - t2).abs() < 1e-9,
        "{name}: second impact {} vs {t2}",
        hit2.t
    );
}

#[test]
fn free_fall_impact_located_to_1e_10_s_and_restart() {
    check_free_fall(&mut Dopri5::new(Options::new(1e-8, 1e-8)), "Dopri5");
    check_free_fall(&mut Dop853::new(Options::new(1e-8, 1e-8)), "Dop853");
    // Rk4's Hermite dense output is exact for the cubic (here quadratic) solution too.
    check_free_fall(&mut Rk4::new(0.37), "Rk4");
}

fn check_several<S: Solver<2>>(solver: &mut S, name: &str, tol: f64) {
    // x = cos t, v = −sin t.
    let sol = solver
        .integrate(
            &Harmonic,
            0.0,
            Vector2::new(1.0, 0.0),
            20.0,
            &Several,
            |_| {},
        )
        .unwrap();
    let StopReason::Event(hit) = sol.stop else {
        panic!("{name}: no stop event")
    };
    assert_eq!(hit.index, 1, "{name}");
    assert!((hit.t - 5.0).abs() < 1e-10, "{name}: {}", hit.t);
    // Recorded, in time order: x = 0 at π/2, v = 0 rising at π, x = 0 at 3π/2.
    let expected = [(0, PI / 2.0), (2, PI), (0, 1.5 * PI)];
    assert_eq!(
        sol.recorded.len(),
        expected.len(),
        "{name}: {:?}",
        sol.recorded
    );
    for (h, (i, t)) in sol.recorded.iter().zip(expected) {
        assert_eq!(h.index, i, "{name}");
        assert!((h.t - t).abs() < tol, "{name}: event {i} at {} vs {t}", h.t);
    }
}

#[test]
fn several_events_recorded_in_order_then_stop() {
    check_several(&mut Dopri5::new(Options::new(1e-12, 1e-12)), "Dopri5", 1e-9);
    check_several(
        &mut Dop853::new(Options::new(1e-12, 1e-12)),
        "Dop853",
        1e-10,
    );
    check_several(&mut Rk4::new(1e-3), "Rk4", 1e-9);
}

/// Several events in the same step are processed in time order, and Record events after the
/// Stop event (in the same step) are not recorded.
#[test]
fn events_within_one_step_in_time_order() {
    struct Thresholds;
    impl EventSet<2> for Thresholds {
        fn len(&self) -> usize {
            3
        }
        fn value(&self, i: usize, t: f64, _y: &SVector<f64, 2>) -> f64 {
            t - [0.7, 0.3, 0.9][i]
        }
        fn direction(&self, _i: usize) -> Direction {
            Direction::Rising
        }
        fn action(&self, i: usize) -> EventAction {
            [EventAction::Stop, EventAction::Record, EventAction::Record][i]
        }
    }
    let mut solver = Rk4::new(1.0);
    let sol = solver
        .integrate(
            &Harmonic,
            0.0,
            Vector2::new(1.0, 0.0),
            2.0,
            &Thresholds,
            |_| {},
        )
        .unwrap();
    assert_eq!(sol.stats.accepted_steps, 1);
    assert_eq!(sol.recorded.len(), 1);
    assert_eq!(sol.recorded[0].index, 1);
    assert!((sol.recorded[0].t - 0.3).abs() < 1e-10);
    let StopReason::Event(hit) = sol.stop else {
        panic!("no stop")
    };
    assert_eq!(hit.index, 0);
    assert!((hit.t - 0.7).abs() < 1e-10);
}

/// A double sign change inside one step is missed (documented behaviour), and found once the
/// step is bounded by h_max.
#[test]
fn double_sign_change_needs_h_max() {
    // g = x − 0.999 is negative except for |t| < 0.0447 around t = 2π, a dip the large steps of a
    // loose tolerance jump over.
    struct Peak;
    impl EventSet<2> for Peak {
        fn len(&self) -> usize {
            1
        }
        fn value(&self, _i: usize, _t: f64, y: &SVector<f64, 2>) -> f64 {
            y[0] - 0.999
        }
        fn direction(&self, _i: usize) -> Direction {
            Direction::Rising
        }
        fn action(&self, _i: usize) -> EventAction {
            EventAction::Stop
        }
    }
    let y0 = Vector2::new(0.0, -1.0); // x = −sin t: peaks at t = 3π/2
    let loose = Options::new(1e-3, 1e-3);
    let sol = Dopri5::new(loose)
        .integrate(&Harmonic, 0.0, y0, 6.0, &Peak, |_| {})
        .unwrap();
    assert_eq!(
        sol.stop,
        StopReason::ReachedEnd,
        "the dip was expected to be missed"
    );
    let sol = Dopri5::new(loose.with_h_max(0.02))
        .integrate(&Harmonic, 0.0, y0, 6.0, &Peak, |_| {})
        .unwrap();
    let StopReason::Event(hit) = sol.stop else {
        panic!("bounded step must catch the crossing")
    };
    let t_exact = 1.5 * PI - (0.999f64).acos();
    assert!((hit.t - t_exact).abs() < 1e-3, "{} vs {t_exact}", hit.t);
}

#[test]
fn backward_integration() {
    let sol = Dopri5::new(Options::new(1e-10, 1e-10))
        .integrate(
            &Harmonic,
            3.0,
            Vector2::new(3.0f64.cos(), -(3.0f64).sin()),
            0.0,
            &NoEvents,
            |s| assert!(s.t_end() < s.t_start()),
        )
        .unwrap();
    assert!(
        (sol.y[0] - 1.0).abs() < 1e-9 && sol.y[1].abs() < 1e-9,
        "{:?}",
        sol.y
    );
    assert_eq!(sol.t, 0.0);
}

/// x = cos t crossing zero (either direction), recorded at every crossing.
struct EveryZeroOfX;
impl EventSet<2> for EveryZeroOfX {
    fn len(&self) -> usize {
        1
    }
    fn value(&self, _i: usize, _t: f64, y: &SVector<f64, 2>) -> f64 {
        y[0]
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Either
    }
    fn action(&self, _i: usize) -> EventAction {
        EventAction::Record
    }
}

/// The root finder converges superlinearly: once the secant has landed on the root, the next
/// trial steps tol/2 across it and the bracket collapses. Six crossings of cos t over 20 s
/// take 23 iterations (about 4 each, from steps of about 0.1 s to 1e-10 s); a root finder that
/// falls back to bisection when the secant lands on a bracket end took 51.
#[test]
fn root_finder_needs_about_four_iterations_per_crossing() {
    let sol = Dopri5::new(Options::new(1e-8, 1e-8))
        .integrate(
            &Harmonic,
            0.0,
            Vector2::new(1.0, 0.0),
            20.0,
            &EveryZeroOfX,
            |_| {},
        )
        .unwrap();
    assert_eq!(sol.recorded.len(), 6);
    for (k, hit) in sol.recorded.iter().enumerate() {
        let exact = (k as f64 + 0.5) * PI;
        // The crossing of the numerical solution: within the integration error of cos t.
        assert!(
            (hit.t - exact).abs() < 2e-8,
            "crossing {k}: {} vs {exact}",
            hit.t
        );
        assert!(hit.y[0].abs() < 1e-9, "crossing {k}: x = {}", hit.y[0]);
    }
    assert!(
        sol.stats.root_iterations <= 6 * 4,
        "{} iterations for 6 crossings",
        sol.stats.root_iterations
    );
}

/// y = t (y' = 1), and an event on a convex function of it: g = exp(k y) − exp(0.7 k).
struct Convex {
    k: f64,
}
impl OdeSystem<2> for Convex {
    fn rhs(&self, _t: f64, _y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Vector2::new(1.0, 0.0)
    }
}
impl EventSet<2> for Convex {
    fn len(&self) -> usize {
        1
    }
    fn value(&self, _i: usize, _t: f64, y: &SVector<f64, 2>) -> f64 {
        (self.k * y[0]).exp() - (0.7 * self.k).exp()
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Rising
    }
    fn action(&self, _i: usize) -> EventAction {
        EventAction::Stop
    }
}

/// On a convex event function regula falsi converges from one side while the other end of the
/// bracket stays put. Over k = 0.5 ... 6 (one RK4 step of 1 s holding the root at 0.7 s) the
/// Anderson–Björck iteration with its three-iteration bisection safeguard takes 46 iterations
/// in all; the Illinois method took 62 with a two-iteration safeguard and 56 with three.
#[test]
fn root_finder_on_convex_event_functions() {
    let mut total = 0;
    for k in [0.5, 1.0, 2.0, 3.0, 4.0, 6.0] {
        let system = Convex { k };
        let sol = Rk4::new(1.0)
            .integrate(&system, 0.0, Vector2::new(0.0, 0.0), 5.0, &system, |_| {})
            .unwrap();
        let StopReason::Event(hit) = sol.stop else {
            panic!("k = {k}: no event")
        };
        assert!((hit.t - 0.7).abs() < 1e-10, "k = {k}: {}", hit.t);
        assert!(hit.t >= 0.7 - 1e-15, "k = {k}: {} before the root", hit.t);
        total += sol.stats.root_iterations;
    }
    assert!(total <= 48, "{total} iterations");
}

/// The harmonic oscillator x = cos t (x' = v, v' = −x) with a Stop event when a condition on x
/// has held for `hold`: `x ≤ −0.5` (`below`) holds on [2π/3, 4π/3] + 2kπ, 2π/3 = 2.094 s at a
/// time; `x ≥ −0.5` holds from the start to 2π/3 and then on [4π/3, 2π + 2π/3], 4π/3 at a time.
struct Held {
    held: edl_ode::HeldCondition,
    below: bool,
}

impl Held {
    fn new(hold: f64, below: bool) -> Self {
        let events = Self {
            held: edl_ode::HeldCondition::new(hold, 1e-12),
            below,
        };
        events
            .held
            .start(0.0, &Vector2::new(1.0, 0.0), |t, y| events.condition(t, y));
        events
    }
    fn condition(&self, _t: f64, y: &SVector<f64, 2>) -> f64 {
        if self.below { y[0] + 0.5 } else { -0.5 - y[0] }
    }
}

impl EventSet<2> for Held {
    fn len(&self) -> usize {
        1
    }
    fn value(&self, _i: usize, t: f64, _y: &SVector<f64, 2>) -> f64 {
        self.held.value(t)
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Rising
    }
    fn action(&self, _i: usize) -> EventAction {
        EventAction::Stop
    }
    fn observe_step(&self, step: &edl_ode::DenseStep<'_, 2>) {
        self.held.observe(step, |t, y| self.condition(t, y));
    }
}

#[test]
fn condition_held_for_a_time() {
    let third = 2.0 * PI / 3.0;
    // Holds shorter than a step (0.01 s, 0.3 s), as long as several steps (1.5 s) and zero;
    // from the start (x ≥ −0.5 for 1 s); longer than the first hold from the start, so reset
    // at 2π/3 and held from 4π/3 (3 s); longer than any hold (2.2 s below: no event by 20 s).
    for (below, hold, expected) in [
        (true, 0.0, Some(third)),
        (true, 0.01, Some(third + 0.01)),
        (true, 0.3, Some(third + 0.3)),
        (true, 1.5, Some(third + 1.5)),
        (false, 1.0, Some(1.0)),
        (false, 3.0, Some(2.0 * third + 3.0)),
        (true, 2.2, None),
    ] {
        for (name, h_max) in [("free steps", None), ("h_max 0.05", Some(0.05))] {
            let mut options = Options::new(1e-12, 1e-12);
            if let Some(h) = h_max {
                options = options.with_h_max(h);
            }
            let events = Held::new(hold, below);
            let sol = Dopri5::new(options)
                .integrate(
                    &Harmonic,
                    0.0,
                    Vector2::new(1.0, 0.0),
                    20.0,
                    &events,
                    |_| {},
                )
                .unwrap();
            let label = format!("hold {hold} s, below {below} ({name})");
            match (sol.stop, expected) {
                (StopReason::Event(hit), Some(t)) => {
                    // The hold's start is located to 1e-12 s on a dense output accurate to
                    // about 1e-11.
                    assert!(
                        (hit.t - t).abs() < 1e-9,
                        "{label}: fired at {} s, expected {t} s",
                        hit.t
                    );
                    assert!(events.held.holding(), "{label}");
                }
                (StopReason::ReachedEnd, None) => assert_eq!(sol.t, 20.0),
                (stop, _) => panic!("{label}: {stop:?}, expected {expected:?}"),
            }
        }
    }
}
