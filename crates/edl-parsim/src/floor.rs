//! The right-hand-side floor of a run: a chain of as many dependent right-hand-side
//! evaluations as the run makes, with nothing else (no step-size control, no dense output,
//! no events, no recorder), against which a run's time is measured (issue 19; the integrator
//! benchmarks' `rhs_chain` for the Arenstorf orbit is the same idea).
//!
//! The evaluations walk along the run's own trajectory, so that each one costs what an
//! evaluation of the run costs there (the upper-atmosphere table above 86 km, the open canopies
//! and their opening laws below the deployments, the wind table, the planet's height): the run's
//! recorded states (every `output_step_s` and at the events), each with its phase's model, are
//! visited in order, evaluation i at sample ⌊i·m/n⌋ of the m samples. Each evaluation's input
//! depends on the previous one's output, as the stages of a Runge–Kutta step do:
//! y_i = y(sample) + c·f_{i−1} with c = 1e-6 s (a tiny stage step), so that the chain cannot be
//! overlapped by the processor beyond what a step's stages allow.
//!
//! The integrator's floor ([`RhsFloor::integrate_phases`]) is the run's integration with
//! nothing around it: each phase integrated by Dopri5 with the run's options (tolerances, step
//! limit, initial step) from the run's state at the phase's start to the time its event was
//! located, without event functions, recorder, maxima or rows. What a run costs beyond it is
//! the price of what the run reports.
//!
//! The set-up ([`RhsFloor::new`]: validation, loading the atmosphere and wind, one run to record
//! the samples) is outside what [`RhsFloor::chain`] does; the chain builds the models of the
//! run's phases (one per phase, as the run does) and evaluates.

use std::path::Path;

use edl_ode::{Dopri5, NoEvents, OdeSystem, Solver};

use crate::case::ParSimCase;
use crate::error::SimError;
use crate::geometry::Geometry;
use crate::model::{Air, CanopyAero, Model, PhaseConfig, RawRow, State};
use crate::sim::{Budget, PhaseSpan, canopies_of, phase_options, run_from};

/// Stage step of the chain's coupling y_i = y(sample) + c·f_{i−1} \[s\].
const COUPLING_S: f64 = 1e-6;

/// A run's trajectory prepared for its right-hand-side floor (module documentation).
#[derive(Debug)]
pub struct RhsFloor<'a> {
    case: &'a ParSimCase,
    geo: Geometry,
    air: Air,
    canopies: Vec<CanopyAero<'a>>,
    mass_kg: f64,
    configs: Vec<PhaseConfig>,
    samples: Vec<RawRow>,
    spans: Vec<PhaseSpan>,
    rhs_evaluations: u64,
}

impl<'a> RhsFloor<'a> {
    /// Validates `case`, loads its atmosphere and wind (files relative to `base_dir`, as
    /// [`crate::run_in`]) and runs its nominal mass once, keeping the recorded states.
    pub fn new(case: &'a ParSimCase, base_dir: Option<&Path>) -> Result<Self, SimError> {
        case.validate()?;
        let air = crate::load_air(case, base_dir, &mut edl_atmos::SoundingFiles::new())?;
        let mut budget = Budget::start(&case.budget);
        let data = run_from(case, air.clone(), 1.0, true, &mut budget, None)?;
        Ok(RhsFloor {
            case,
            geo: Geometry::of(case),
            air,
            canopies: canopies_of(case),
            mass_kg: case.body.mass_kg,
            configs: data.configs,
            samples: data.rows,
            spans: data.spans,
            rhs_evaluations: data.summary.stats.rhs_evaluations,
        })
    }

    /// The right-hand-side evaluations of the nominal run (the chain's length for the floor).
    pub fn rhs_evaluations(&self) -> u64 {
        self.rhs_evaluations
    }

    /// The models of the run's phases, one per configuration.
    fn models(&self) -> Vec<Model<'_>> {
        self.configs
            .iter()
            .map(|c| {
                Model::new(
                    &self.case.body,
                    &self.geo,
                    &self.air,
                    &self.canopies,
                    self.mass_kg,
                    c,
                )
            })
            .collect()
    }

    /// The integrator's floor (module documentation): every phase integrated as the run
    /// integrates it, without events or recording; returns the right-hand-side evaluations
    /// and the state at the last phase's end (`None` if an integration fails).
    pub fn integrate_phases(&self) -> Option<(u64, [f64; 6])> {
        let models = self.models();
        let ig = &self.case.integration;
        let mut evaluations = 0;
        let mut y = State::zeros();
        for s in &self.spans {
            let model = models.get(s.config as usize)?;
            let options = phase_options(ig, s.h_max, s.h_initial, s.t1 - s.t0);
            let sol = Dopri5::new(options)
                .integrate(model, s.t0, s.y0, s.t1, &NoEvents, |_| {})
                .ok()?;
            evaluations += sol.stats.rhs_evaluations;
            y = sol.y;
        }
        Some((evaluations, [y[0], y[1], y[2], y[3], y[4], y[5]]))
    }

    /// `n` dependent right-hand-side evaluations along the trajectory; returns the last one.
    pub fn chain(&self, n: u64) -> [f64; 6] {
        let models = self.models();
        let m = self.samples.len() as u64;
        let mut f = State::zeros();
        if m == 0 || models.is_empty() {
            return [0.0; 6];
        }
        for i in 0..n {
            let s = &self.samples[usize::try_from(i * m / n.max(1)).unwrap_or(0)];
            let Some(model) = models.get(s.config as usize) else {
                continue;
            };
            let y = State::from(s.y) + COUPLING_S * f;
            f = model.rhs(s.t, &y);
        }
        [f[0], f[1], f[2], f[3], f[4], f[5]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::tests::stratos3;

    /// The floor's length is the run's count (3234 for the Stratos III example, the count the
    /// benchmarks quote); its first evaluation is the right-hand side at the first recorded
    /// state (the coupling of a zero previous output adds nothing); the chain stays finite
    /// along the whole trajectory and ends at the landing.
    #[test]
    fn the_chain_walks_the_run_s_trajectory() {
        let case = stratos3();
        let floor = match RhsFloor::new(&case, None) {
            Ok(f) => f,
            Err(e) => panic!("{e}"),
        };
        let n = floor.rhs_evaluations();
        assert_eq!(n, 3234);
        let first = &floor.samples[0];
        let model = Model::new(
            &case.body,
            &floor.geo,
            &floor.air,
            &floor.canopies,
            floor.mass_kg,
            &floor.configs[first.config as usize],
        );
        let direct = model.rhs(first.t, &State::from(first.y));
        assert_eq!(floor.chain(1), [0, 1, 2, 3, 4, 5].map(|i| direct[i]));
        let last = floor.chain(n);
        assert!(last.iter().all(|v| v.is_finite()), "{last:?}");
        // The last evaluation is at the last sample, the landing: its first three components
        // are the velocity there (plus c·acceleration, under 1e-5 m/s at a steady descent),
        // whose magnitude is the summary's landing speed (inertial = Earth-relative here).
        let landing = match crate::run(&case) {
            Ok(o) => o.summary().landing.speed_m_s,
            Err(e) => panic!("{e}"),
        };
        let speed = (last[0] * last[0] + last[1] * last[1] + last[2] * last[2]).sqrt();
        assert!((speed - landing).abs() < 1e-5, "{speed} vs {landing}");
        assert_eq!(floor.chain(0), [0.0; 6]);
    }

    /// The integrator's floor makes the run's steps: its evaluations are the run's, but for
    /// the last step of each phase (which reaches the event's time instead of locating it),
    /// and it ends where the run lands.
    #[test]
    fn the_integrator_floor_retraces_the_run() {
        let case = stratos3();
        let floor = match RhsFloor::new(&case, None) {
            Ok(f) => f,
            Err(e) => panic!("{e}"),
        };
        let Some((evaluations, y)) = floor.integrate_phases() else {
            panic!("the floor's integration failed");
        };
        let run_evaluations = floor.rhs_evaluations();
        let phases = floor.spans.len() as u64;
        assert!(
            evaluations.abs_diff(run_evaluations) <= 6 * phases,
            "{evaluations} vs {run_evaluations} over {phases} phases"
        );
        // the run's landing is located on its last step's interpolant, the floor's is that
        // step's end: the same state to the interpolant's error (1.2e-8 m, 1.7e-8 m/s seen)
        let landing = floor.samples.last().map(|s| s.y).unwrap_or_default();
        for (i, (a, b)) in y.iter().zip(landing.iter()).enumerate() {
            assert!((a - b).abs() < 1e-6, "component {i}: {a} vs {b}");
        }
    }
}
