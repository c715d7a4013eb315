//! The Arenstorf runs of `integrators.rs` (the same adapters, compiled into a binary of their
//! own), timed as the best of interleaved rounds instead of by criterion: every round runs each
//! configuration 50 times in turn, and the fastest round of each is kept, which is robust to
//! other load on the machine.
//!
//! Why a second binary: the competitors' generic integrators are instantiated here, and how
//! their code is split into codegen units (and so what the compiler inlines) depends on the
//! binary. ode_solvers' DOP853 runs about 1.55× faster in this binary than in the criterion one;
//! edl's times change by a few per cent. The comparison in benches/README.md takes, for each
//! competitor, the faster of the two. Run with
//! `cargo bench -p edl-benches --bench arenstorf_rounds [-- ROUNDS]` (default 15).

use std::hint::black_box;
use std::time::Instant;

#[path = "integrators.rs"]
#[allow(dead_code)]
mod integrators;

fn main() {
    // `cargo bench` passes `--bench`; a number among the arguments is the round count.
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(15);
    let reps = 50;
    println!("Arenstorf, best of {rounds} interleaved rounds of {reps} runs (µs per run)");
    for tol in [1e-7, 1e-10] {
        // Every configuration as one job: the competitors' runs, then edl's two floors.
        let mut jobs: Vec<(String, Box<dyn Fn()>)> = integrators::runners()
            .into_iter()
            .map(|(name, run)| {
                let job: Box<dyn Fn()> = Box::new(move || {
                    black_box(run(black_box(tol)));
                });
                (name.to_string(), job)
            })
            .collect();
        for (dop853, label) in [(false, "Dopri5"), (true, "Dop853")] {
            let n = integrators::rhs_evaluations(dop853, tol);
            let job: Box<dyn Fn()> = Box::new(move || {
                black_box(integrators::rhs_chain(black_box(n)));
            });
            jobs.push((format!("floor: RHS chain, as many as edl {label}"), job));
        }
        let mut best = vec![f64::INFINITY; jobs.len()];
        for _ in 0..rounds {
            for ((_, job), best) in jobs.iter().zip(best.iter_mut()) {
                let start = Instant::now();
                for _ in 0..reps {
                    job();
                }
                *best = best.min(start.elapsed().as_secs_f64() * 1e6 / reps as f64);
            }
        }
        for ((name, _), b) in jobs.iter().zip(&best) {
            println!("{tol:>7.0e} {name:<40} {b:>8.1}");
        }
    }
}
