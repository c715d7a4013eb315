//! The edl benchmark package.
//!
//! The criterion benchmarks are the files of `benches/` (`cargo bench -p edl-benches`, one group
//! with `--bench atmosphere | integrators | parsim | tumsim | study`); what they measure and
//! the figures measured on the project machine are in `benches/README.md`. The competitor ODE
//! crates are dev-dependencies of this package only. This library target holds what several
//! benchmarks share: [`cpu_seconds`].

/// CPU time (user + system) of this process so far \[s\], from /proc/self/stat (ticks of
/// 10 ms; 0 where that file cannot be read): on a machine shared with other jobs the steadier
/// figure beside the wall clock.
pub fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks = |k: usize| {
        fields
            .get(k)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}
