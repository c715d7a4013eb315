//! Integrator benchmarks: edl-ode against the Rust ODE crates on the same problems.
//!
//! 1. The Arenstorf orbit (Hairer, Nørsett & Wanner, *Solving ODEs I*, section II.0) over one
//!    period, rtol = atol = 1e-7 and 1e-10, Dormand–Prince 5(4) and 8(5,3) of every crate, the
//!    same right-hand side (the same arithmetic, written once in `arenstorf_rhs`), each crate's
//!    lightest output mode, each crate's own initial step strategy. Beside them, the floor of
//!    each edl run: a bare chain of as many dependent RHS evaluations (`rhs_chain`).
//! 2. A 4-state ballistic entry (planar point mass, Earth-centred Cartesian coordinates,
//!    point-mass gravity, exponential atmosphere, drag) from 120 km at 7.5 km/s, stopped at 10 km
//!    altitude by an event located on the dense output: the cost of event location.
//!
//! Before timing, one run of each configuration prints its RHS evaluations, steps and error, so
//! that the README can put the work beside the time. Run with
//! `cargo bench -p edl-benches --bench integrators`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use edl_ode::{
    Direction, Dop853, Dopri5, EventAction, EventSet, NoEvents, OdeSystem, Options, Solver,
    StopReason,
};
use nalgebra::{SVector, Vector4};

// ------------------------------------------------------------------------------------------
// Arenstorf orbit
// ------------------------------------------------------------------------------------------

const MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)]
const T_END: f64 = 17.065_216_560_157_962_558_891_720_624_9;
#[allow(clippy::excessive_precision)]
const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
/// y(T) from a Mathematica run (quoted by russell_ode's samples); the orbit is periodic.
#[allow(clippy::excessive_precision)]
const Y_REF: [f64; 4] = [
    0.993_999_999_999_992_807_510_047_223_826_42,
    2.422_843_940_671_7e-14,
    3.663_156_359_151_3e-12,
    -2.001_585_106_380_200_517_606_740_881_397_0,
];

/// The right-hand side shared by all crates (inlined into each adapter).
#[inline(always)]
fn arenstorf_rhs(y: &[f64; 4]) -> [f64; 4] {
    let amup = 1.0 - MU;
    let r1 = (y[0] + MU) * (y[0] + MU) + y[1] * y[1];
    let r1 = r1 * r1.sqrt();
    let r2 = (y[0] - amup) * (y[0] - amup) + y[1] * y[1];
    let r2 = r2 * r2.sqrt();
    [
        y[2],
        y[3],
        y[0] + 2.0 * y[3] - amup * (y[0] + MU) / r1 - MU * (y[0] - amup) / r2,
        y[1] - 2.0 * y[2] - amup * y[1] / r1 - MU * y[1] / r2,
    ]
}

fn max_err(y: &[f64]) -> f64 {
    y.iter()
        .zip(Y_REF.iter())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

struct EdlArenstorf;
impl OdeSystem<4> for EdlArenstorf {
    #[inline(always)]
    fn rhs(&self, _t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        Vector4::from(arenstorf_rhs(&[y[0], y[1], y[2], y[3]]))
    }
}

/// (rhs evaluations, accepted, rejected, max error)
pub(crate) type Work = (u64, u64, u64, f64);

fn edl_run<S: Solver<4>>(mut solver: S) -> Work {
    let sol = solver
        .integrate(
            &EdlArenstorf,
            0.0,
            Vector4::from(Y0),
            T_END,
            &NoEvents,
            |_| {},
        )
        .expect("edl integration");
    (
        sol.stats.rhs_evaluations,
        sol.stats.accepted_steps,
        sol.stats.rejected_steps,
        max_err(sol.y.as_slice()),
    )
}

mod ode_solvers_adapter {
    use super::*;
    use ode_solvers::{OutputType, System, Vector4 as V4};

    pub struct Arenstorf;
    impl System<f64, V4<f64>> for Arenstorf {
        #[inline(always)]
        fn system(&self, _t: f64, y: &V4<f64>, dy: &mut V4<f64>) {
            let f = arenstorf_rhs(&[y[0], y[1], y[2], y[3]]);
            dy.copy_from_slice(&f);
        }
    }

    pub fn dopri5(tol: f64) -> Work {
        let y0 = V4::new(Y0[0], Y0[1], Y0[2], Y0[3]);
        let mut s = ode_solvers::Dopri5::new(Arenstorf, 0.0, T_END, T_END, y0, tol, tol);
        s.set_output(OutputType::Sparse);
        let st = s.integrate().expect("ode_solvers");
        let y = s.y_out().last().expect("a point");
        (
            u64::from(st.num_eval),
            u64::from(st.accepted_steps),
            u64::from(st.rejected_steps),
            max_err(y.as_slice()),
        )
    }

    pub fn dop853(tol: f64) -> Work {
        let y0 = V4::new(Y0[0], Y0[1], Y0[2], Y0[3]);
        let mut s = ode_solvers::Dop853::new(Arenstorf, 0.0, T_END, T_END, y0, tol, tol);
        s.set_output(OutputType::Sparse);
        let st = s.integrate().expect("ode_solvers");
        let y = s.y_out().last().expect("a point");
        (
            u64::from(st.num_eval),
            u64::from(st.accepted_steps),
            u64::from(st.rejected_steps),
            max_err(y.as_slice()),
        )
    }
}

mod differential_equations_adapter {
    use super::*;
    use differential_equations::prelude::*;

    pub struct Arenstorf;
    impl ODE<f64, [f64; 4]> for Arenstorf {
        #[inline(always)]
        fn diff(&self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
            *dydt = arenstorf_rhs(y);
        }
    }

    fn work(sol: &Solution<f64, [f64; 4]>) -> Work {
        let y = sol.y.last().expect("a point");
        (
            sol.evals.function as u64,
            sol.steps.accepted as u64,
            sol.steps.rejected as u64,
            max_err(y),
        )
    }

    pub fn dopri5(tol: f64) -> Work {
        let sol = IVP::ode(&Arenstorf, 0.0, T_END, Y0)
            .method(ExplicitRungeKutta::dopri5().rtol(tol).atol(tol))
            .solve()
            .expect("differential-equations");
        work(&sol)
    }

    pub fn dop853(tol: f64) -> Work {
        let sol = IVP::ode(&Arenstorf, 0.0, T_END, Y0)
            .method(ExplicitRungeKutta::dop853().rtol(tol).atol(tol))
            .solve()
            .expect("differential-equations");
        work(&sol)
    }
}

mod russell_adapter {
    use super::*;
    use russell_lab::Vector;
    use russell_ode::prelude::*;

    fn run(method: Method, tol: f64) -> Work {
        let system = System::new(4, |f: &mut Vector, _x: f64, y: &Vector, _a: &mut NoArgs| {
            let r = arenstorf_rhs(&[y[0], y[1], y[2], y[3]]);
            for i in 0..4 {
                f[i] = r[i];
            }
            Ok(())
        });
        let mut params = Params::new(method);
        params.set_tolerances(tol, tol, None).expect("tolerances");
        let mut solver = OdeSolver::new(params, system).expect("russell solver");
        let mut y = Vector::from(&Y0);
        let mut args: NoArgs = 0;
        solver
            .solve(&mut y, 0.0, T_END, None, &mut args, None)
            .expect("russell solve");
        let st = solver.stats();
        (
            st.n_function as u64,
            st.n_accepted as u64,
            st.n_rejected as u64,
            max_err(y.as_data()),
        )
    }

    pub fn dopri5(tol: f64) -> Work {
        run(Method::DoPri5, tol)
    }

    pub fn dop853(tol: f64) -> Work {
        run(Method::DoPri8, tol)
    }
}

mod diffsol_adapter {
    use super::*;
    use diffsol::{NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, Vector};

    /// diffsol has no Dormand–Prince pair: its explicit method is Tsitouras' 5(4) (TSIT45).
    pub fn tsit45(tol: f64) -> Work {
        let count = std::cell::Cell::new(0u64);
        let problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .rtol(tol)
            .atol([tol; 4])
            .rhs(|x: &[f64], _p: &[f64], _t: f64, y: &mut [f64]| {
                count.set(count.get() + 1);
                let f = arenstorf_rhs(&[x[0], x[1], x[2], x[3]]);
                y.copy_from_slice(&f);
            })
            .init(
                |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&Y0),
                4,
            )
            .build()
            .expect("diffsol problem");
        let mut solver = problem.tsit45().expect("diffsol tsit45");
        solver.set_stop_time(T_END).expect("stop time");
        while !matches!(
            solver.step().expect("diffsol step"),
            OdeSolverStopReason::TstopReached
        ) {}
        let y: Vec<f64> = solver.state().y.clone_as_vec();
        let st = solver.get_statistics();
        let rejected = st.number_of_error_test_failures as u64;
        (
            count.get(),
            st.number_of_steps as u64,
            rejected,
            max_err(&y),
        )
    }
}

pub(crate) type Runner = fn(f64) -> Work;

pub(crate) fn runners() -> Vec<(&'static str, Runner)> {
    vec![
        ("edl Dopri5", |tol| {
            edl_run(Dopri5::new(Options::new(tol, tol)))
        }),
        ("edl Dop853", |tol| {
            edl_run(Dop853::new(Options::new(tol, tol)))
        }),
        ("ode_solvers Dopri5", ode_solvers_adapter::dopri5),
        ("ode_solvers Dop853", ode_solvers_adapter::dop853),
        (
            "differential-equations DOPRI5",
            differential_equations_adapter::dopri5,
        ),
        (
            "differential-equations DOP853",
            differential_equations_adapter::dop853,
        ),
        ("russell_ode DoPri5", russell_adapter::dopri5),
        ("russell_ode DoPri8", russell_adapter::dop853),
        ("diffsol TSIT45", diffsol_adapter::tsit45),
    ]
}

/// The RHS evaluations of edl's adaptive run at `tol`.
pub(crate) fn rhs_evaluations(dop853: bool, tol: f64) -> u64 {
    if dop853 {
        edl_run(Dop853::new(Options::new(tol, tol))).0
    } else {
        edl_run(Dopri5::new(Options::new(tol, tol))).0
    }
}

/// The floor of any explicit Runge–Kutta run that evaluates the right-hand side `n` times:
/// `n` evaluations of the same RHS in a chain, each one's input formed from the previous one's
/// output by one multiply-add, as in a Runge–Kutta stage (`y_i = s_i + k_{i−1} · h a_{i,i−1}`).
/// The stages of a Runge–Kutta step form such a chain (every stage needs the previous one),
/// and the first stage of a step waits for the error norm and the step-size controller of the
/// previous one, which this chain leaves out. The difference between an integrator's time and
/// this floor is what its stage sums, error estimate and controller add to the chain.
pub(crate) fn rhs_chain(n: u64) -> [f64; 4] {
    let base = Y0;
    let c = 1e-6;
    let mut k = [0.0; 4];
    for _ in 0..n {
        let y = [
            base[0] + k[0] * c,
            base[1] + k[1] * c,
            base[2] + k[2] * c,
            base[3] + k[3] * c,
        ];
        k = arenstorf_rhs(&y);
    }
    k
}

fn report_work() {
    println!("\nArenstorf orbit, one period: work and error of one run (same RHS, rtol = atol)");
    println!(
        "{:<32} {:>7} {:>8} {:>7} {:>7} {:>10}",
        "configuration", "tol", "RHS", "accept", "reject", "max |err|"
    );
    for tol in [1e-7, 1e-10] {
        for (name, run) in runners() {
            let (nf, na, nr, e) = run(tol);
            println!("{name:<32} {tol:>7.0e} {nf:>8} {na:>7} {nr:>7} {e:>10.2e}");
        }
    }
    let (t_hit, y_hit, stats) = entry_edl::<true>(true);
    println!(
        "\nballistic entry (edl Dopri5, rtol 1e-8): 10 km reached at t = {t_hit:.6} s, \
         v = {:.3} m/s, {} RHS, {} accepted, {} root iterations",
        y_hit.fixed_rows::<2>(2).norm(),
        stats.rhs_evaluations,
        stats.accepted_steps,
        stats.root_iterations
    );
}

fn arenstorf(c: &mut Criterion) {
    report_work();
    for (tol, label) in [(1e-7, "1e-7"), (1e-10, "1e-10")] {
        let mut g = c.benchmark_group(format!("arenstorf_{label}"));
        g.measurement_time(Duration::from_secs(3));
        g.warm_up_time(Duration::from_secs(1));
        for (name, run) in runners() {
            g.bench_function(name, |b| b.iter(|| run(black_box(tol))));
        }
        for (dop853, name) in [
            (false, "floor: RHS chain, as many as edl Dopri5"),
            (true, "floor: RHS chain, as many as edl Dop853"),
        ] {
            let n = rhs_evaluations(dop853, tol);
            g.bench_function(name, |b| b.iter(|| rhs_chain(black_box(n))));
        }
        g.finish();
    }
}

// ------------------------------------------------------------------------------------------
// Ballistic entry with an altitude event
// ------------------------------------------------------------------------------------------

const R_E: f64 = 6_371_000.0;
const GM: f64 = 3.986_004_418e14;
const RHO0: f64 = 1.225;
const SCALE_H: f64 = 7_200.0;
/// m / (C_D A) [kg/m²].
const BALLISTIC: f64 = 300.0;

/// State (x, y, vx, vy) in an Earth-centred plane [m, m/s].
struct Entry;
impl OdeSystem<4> for Entry {
    #[inline(always)]
    fn rhs(&self, _t: f64, s: &SVector<f64, 4>) -> SVector<f64, 4> {
        let r2 = s[0] * s[0] + s[1] * s[1];
        let r = r2.sqrt();
        let g = -GM / (r2 * r);
        let rho = RHO0 * (-(r - R_E) / SCALE_H).exp();
        let v = (s[2] * s[2] + s[3] * s[3]).sqrt();
        let k = -0.5 * rho * v / BALLISTIC;
        Vector4::new(s[2], s[3], g * s[0] + k * s[2], g * s[1] + k * s[3])
    }
}

/// Altitude 10 km, falling: stop.
struct Altitude;
impl EventSet<4> for Altitude {
    fn len(&self) -> usize {
        1
    }
    fn value(&self, _i: usize, _t: f64, s: &SVector<f64, 4>) -> f64 {
        (s[0] * s[0] + s[1] * s[1]).sqrt() - R_E - 10_000.0
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn action(&self, _i: usize) -> EventAction {
        EventAction::Stop
    }
}

fn entry_y0() -> SVector<f64, 4> {
    let r0 = R_E + 120_000.0;
    let (v0, gamma) = (7_500.0_f64, (-5.0_f64).to_radians());
    Vector4::new(0.0, r0, v0 * gamma.cos(), v0 * gamma.sin())
}

/// The time at which the entry reaches 10 km (edl Dopri5 with the event, computed once).
fn entry_event_time() -> f64 {
    static T: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *T.get_or_init(|| entry_edl::<true>(true).0)
}

/// Integrates the entry with the altitude event (`EVENT`) or to a fixed end time.
fn entry_edl<const EVENT: bool>(dopri5: bool) -> (f64, SVector<f64, 4>, edl_ode::Stats) {
    let opts = Options::new(1e-8, 1e-6);
    let y0 = entry_y0();
    // Without the event: to the time at which the event fires (found once, with the event).
    let t_end = if EVENT { 2_000.0 } else { entry_event_time() };
    let sol = if dopri5 {
        if EVENT {
            Dopri5::new(opts).integrate(&Entry, 0.0, y0, t_end, &Altitude, |_| {})
        } else {
            Dopri5::new(opts).integrate(&Entry, 0.0, y0, t_end, &NoEvents, |_| {})
        }
    } else if EVENT {
        Dop853::new(opts).integrate(&Entry, 0.0, y0, t_end, &Altitude, |_| {})
    } else {
        Dop853::new(opts).integrate(&Entry, 0.0, y0, t_end, &NoEvents, |_| {})
    }
    .expect("entry");
    if EVENT {
        assert!(
            matches!(sol.stop, StopReason::Event(_)),
            "the entry must reach 10 km"
        );
    }
    (sol.t, sol.y, sol.stats)
}

fn entry(c: &mut Criterion) {
    let mut g = c.benchmark_group("ballistic_entry");
    g.measurement_time(Duration::from_secs(3));
    g.warm_up_time(Duration::from_secs(1));
    g.bench_function("edl Dopri5, altitude event", |b| {
        b.iter(|| entry_edl::<true>(black_box(true)))
    });
    g.bench_function("edl Dopri5, no event (fixed end)", |b| {
        b.iter(|| entry_edl::<false>(black_box(true)))
    });
    g.bench_function("edl Dop853, altitude event", |b| {
        b.iter(|| entry_edl::<true>(black_box(false)))
    });
    g.bench_function("edl Dop853, no event (fixed end)", |b| {
        b.iter(|| entry_edl::<false>(black_box(false)))
    });
    g.finish();
}

// ------------------------------------------------------------------------------------------
// LU factorisation + solve of a small Newton matrix: edl's fixed-size LU (what Bdf uses),
// nalgebra's fixed-size LU, faer's dynamic LU.
// ------------------------------------------------------------------------------------------

/// A deterministic, diagonally dominant N×N matrix (like I − c J for a moderate c).
fn newton_matrix<const N: usize>() -> nalgebra::SMatrix<f64, N, N> {
    nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| {
        if i == j {
            4.0 + i as f64
        } else {
            ((i * 7 + j * 3) % 5) as f64 * 0.25 - 0.5
        }
    })
}

fn lu_bench<const N: usize>(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>)
where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    use faer::linalg::solvers::Solve;
    let a = newton_matrix::<N>();
    let b = SVector::<f64, N>::from_fn(|i, _| 1.0 + i as f64);
    g.bench_function(format!("edl fixed-size LU {N}x{N}"), |bch| {
        bch.iter(|| {
            let lu = edl_ode::linalg::Lu::new(black_box(a)).expect("regular");
            lu.solve(black_box(&b))
        })
    });
    g.bench_function(format!("nalgebra fixed-size LU {N}x{N}"), |bch| {
        bch.iter(|| black_box(a).lu().solve(black_box(&b)).expect("regular"))
    });
    let af = faer::Mat::<f64>::from_fn(N, N, |i, j| a[(i, j)]);
    let bf = faer::Mat::<f64>::from_fn(N, 1, |i, _| b[i]);
    g.bench_function(format!("faer dynamic LU {N}x{N}"), |bch| {
        bch.iter(|| black_box(&af).partial_piv_lu().solve(black_box(&bf)))
    });
}

fn lu(c: &mut Criterion) {
    let mut g = c.benchmark_group("newton_lu");
    g.measurement_time(Duration::from_secs(2));
    g.warm_up_time(Duration::from_millis(500));
    lu_bench::<3>(&mut g);
    lu_bench::<8>(&mut g);
    g.finish();
}

criterion_group!(benches, arenstorf, entry, lu);
criterion_main!(benches);
