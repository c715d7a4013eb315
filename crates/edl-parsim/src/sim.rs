//! The phase-by-phase driver: events, configuration switches, output recording and maxima.
//!
//! Bounded work (DESIGN.md §5): the run's step budget (`budget.max_steps`, over all phases and
//! the mass variants) is each phase's `max_steps` less what earlier phases used, its wall-clock
//! budget (`budget.max_wall_time_s`, from the start of the run) edl-ode's deadline, read between
//! steps; the golden-section search ends on an iteration count as well as on its tolerance; the
//! recorder never stores more than [`MAX_TRAJECTORY_SAMPLES`] rows (it reserves at most
//! 200 000 up front and fails the run when the limit is reached). No output holds a
//! non-finite number: every accepted step's end values (the maxima's candidates), every row's
//! state, every event and the summary are checked, and the first non-finite one fails the run
//! naming the quantity, the time and the phase ([`SimError::NonFinite`]).

use std::time::{Duration, Instant};

use edl_core::budget::RunBudget;
use edl_core::finite::first_non_finite;
use edl_ode::{
    DenseStep, Direction, Dopri5, EventAction, EventSet, OdeError, Options, Solver, StopReason,
};

use crate::case::{EarthModel, Inflation, ParSimCase, Trigger};
use crate::error::{SimError, StateReached};
use crate::model::{
    Air, CanopyAero, Diag, Model, PhaseConfig, Planet, Q_BODY, Q_DECEL, Q_DYNP, Q_HEAT, Q_MACH,
    Q_SPEED, Q_STAGE0, Q_TOTAL, RawRow, Shock, State,
};
use crate::opening::AreaLaw;
use crate::output::{
    At, EnvelopeResult, Event, InitialSummary, Landing, LimitCheck, MAX_TRAJECTORY_SAMPLES,
    MaxSpeed, PeakForce, RangeCheck, Row, RunStats, StageSummary, StateAt, Summary,
};
use crate::warnings::{RunFacts, run_warnings};

/// Most iterations of the golden-section search: 0.618^100 ≈ 1e-21, far below its tolerance
/// (1e-7 of the step, reached after 34), so the count ends only a search whose tolerance has
/// underflowed (a step of 1e-300 s) or that rounding keeps from shrinking.
const MAX_GOLDEN_ITERATIONS: u32 = 100;

/// Names of the state components, for messages.
const STATE_NAMES: [&str; 4] = ["x_m", "z_m", "vx_m_s", "vz_m_s"];

/// The work budget of one run (nominal mass and mass variants together).
pub(crate) struct Budget {
    max_steps: u64,
    used_steps: u64,
    max_wall_time_s: f64,
    deadline: Instant,
}

impl Budget {
    /// The budget of a run starting now.
    pub(crate) fn start(b: &RunBudget) -> Self {
        let now = Instant::now();
        // A wall time beyond what `Instant` can represent is no limit.
        let deadline = Duration::try_from_secs_f64(b.max_wall_time_s)
            .ok()
            .and_then(|d| now.checked_add(d))
            .unwrap_or(now + Duration::from_secs(86_400 * 365));
        Budget {
            max_steps: b.max_steps,
            used_steps: 0,
            max_wall_time_s: b.max_wall_time_s,
            deadline,
        }
    }

    fn remaining_steps(&self) -> u64 {
        self.max_steps.saturating_sub(self.used_steps)
    }

    fn step_limit(&self) -> String {
        format!("step budget (budget.max_steps = {})", self.max_steps)
    }

    fn wall_limit(&self) -> String {
        format!(
            "wall-clock budget (budget.max_wall_time_s = {} s)",
            edl_core::limits::format_number(self.max_wall_time_s)
        )
    }
}

/// The name of maxima quantity `k` (its trajectory column).
fn quantity_name(case: &ParSimCase, k: usize) -> String {
    match k {
        Q_SPEED => "speed_m_s".to_string(),
        Q_MACH => "mach".to_string(),
        Q_DYNP => "dynamic_pressure_Pa".to_string(),
        Q_HEAT => "heat_flux_W_m2".to_string(),
        Q_DECEL => "deceleration_g".to_string(),
        Q_BODY => "body_drag_N".to_string(),
        Q_TOTAL => "total_force_N".to_string(),
        _ => case.stages.get(k - Q_STAGE0).map_or_else(
            || format!("quantity {k}"),
            |s| format!("force_{}_N", s.name),
        ),
    }
}

/// Golden-section search for the maximum of `f` on `[a, b]`; `f(t)` gives (value, altitude).
/// Ends when the bracket is below `1e-7·(b − a)` or after [`MAX_GOLDEN_ITERATIONS`]; returns
/// (t, value, altitude) of the better inner point.
fn golden_max(mut f: impl FnMut(f64) -> (f64, f64), a: f64, b: f64) -> (f64, f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut lo, mut hi) = (a, b);
    let mut x1 = hi - INV_PHI * (hi - lo);
    let mut x2 = lo + INV_PHI * (hi - lo);
    let (mut f1, mut h1) = f(x1);
    let (mut f2, mut h2) = f(x2);
    let tol = 1e-7 * (b - a);
    let mut iterations = 0;
    while hi - lo > tol && iterations < MAX_GOLDEN_ITERATIONS {
        iterations += 1;
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            h1 = h2;
            x2 = lo + INV_PHI * (hi - lo);
            (f2, h2) = f(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            h2 = h1;
            x1 = hi - INV_PHI * (hi - lo);
            (f1, h1) = f(x1);
        }
    }
    if f1 >= f2 { (x1, f1, h1) } else { (x2, f2, h2) }
}

/// Maxima bookkeeping: value, time, altitude.
#[derive(Clone, Copy, Debug)]
struct Best {
    value: f64,
    t: f64,
    altitude: f64,
}

/// Records rows, maxima (on the dense output) and the heat load.
struct Recorder {
    nq: usize,
    best: Vec<Best>,
    prev_vals: Vec<f64>,
    heat_at: Option<(f64, f64)>,
    heat_load: f64,
    theta_ref: f64,
    keep_rows: bool,
    rows: Vec<RawRow>,
    /// Index of the current phase configuration (for the rows).
    config: u32,
    grid_t0: f64,
    grid_dt: f64,
    phase: u32,
    tmp_loads: Vec<f64>,
    va: Vec<f64>,
    vb: Vec<f64>,
    vc: Vec<f64>,
    vg: Vec<f64>,
    /// d(heat flux)/dt at the end of the last step (at the start of the next).
    heat_slope: Option<f64>,
    rising: Vec<bool>,
    slope_known: bool,
    /// The last accepted state (time, state) before any non-finite value: the "last good
    /// state" of error messages.
    last: (f64, State),
    /// The first non-finite quantity seen: (time, quantity index, value).
    bad: Option<(f64, usize, f64)>,
    /// The trajectory reached [`MAX_TRAJECTORY_SAMPLES`] rows.
    overflow: bool,
}

impl Recorder {
    fn new(n_stages: usize, keep_rows: bool, grid_t0: f64, grid_dt: f64, theta0: f64) -> Self {
        let nq = Q_STAGE0 + n_stages;
        Recorder {
            nq,
            best: vec![
                Best {
                    value: f64::NEG_INFINITY,
                    t: grid_t0,
                    altitude: 0.0,
                };
                nq
            ],
            prev_vals: vec![0.0; nq],
            heat_at: None,
            heat_load: 0.0,
            theta_ref: theta0,
            keep_rows,
            rows: Vec::new(),
            config: 0,
            grid_t0,
            grid_dt,
            phase: 0,
            tmp_loads: vec![0.0; n_stages],
            va: vec![0.0; nq],
            vb: vec![0.0; nq],
            vc: vec![0.0; nq],
            vg: vec![0.0; nq],
            heat_slope: None,
            rising: vec![false; nq],
            slope_known: false,
            last: (grid_t0, State::zeros()),
            bad: None,
            overflow: false,
        }
    }

    #[inline]
    fn candidate(&mut self, k: usize, v: f64, t: f64, altitude: f64) {
        if v > self.best[k].value {
            self.best[k] = Best {
                value: v,
                t,
                altitude,
            };
        }
    }

    #[inline]
    fn push_row(&mut self, t: f64, y: &State) {
        if self.keep_rows {
            if self.rows.len() >= MAX_TRAJECTORY_SAMPLES {
                self.overflow = true;
                return;
            }
            // No finite check here: a row is interpolated between accepted states, which
            // edl-ode checks (`OdeError::NonFinite`), and the trajectory writer refuses any
            // non-finite value of the columns derived from it.
            self.rows.push(RawRow {
                t,
                y: [y[0], y[1], y[2], y[3]],
                phase: self.phase,
                config: self.config,
            });
        }
    }

    /// A phase start (or the landing): a row, candidates for the maxima, the heat load.
    fn point(&mut self, model: &Model<'_>, t: f64, y: &State) {
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut vals = std::mem::take(&mut self.prev_vals);
        let altitude = model.quantities(t, y, &mut loads, &mut vals);
        for (k, &v) in vals.iter().enumerate() {
            self.candidate(k, v, t, altitude);
        }
        self.check_finite(t, &vals);
        if self.bad.is_none() {
            self.last = (t, *y);
        }
        self.heat_at = Some((t, vals[Q_HEAT]));
        let g = model.planet.geometry(y);
        self.theta_ref = model.planet.unwrap(g.theta, self.theta_ref);
        self.push_row(t, y);
        self.tmp_loads = loads;
        self.prev_vals = vals;
        self.slope_known = false;
    }

    /// The first non-finite value of `vals` at `t`, remembered for the error (cheap: a few
    /// comparisons per accepted step; never inside the right-hand side).
    #[inline]
    fn check_finite(&mut self, t: f64, vals: &[f64]) {
        // v·0 is 0 for a finite v and NaN otherwise: one branch-free sum for the usual case.
        let all_finite = vals.iter().map(|v| v * 0.0).sum::<f64>() == 0.0;
        if self.bad.is_none() && !all_finite {
            // Name the cause rather than what follows from it: the stage loads and the body
            // drag before the total force and the deceleration they make up.
            let order = (Q_STAGE0..vals.len())
                .chain([Q_BODY, Q_SPEED, Q_MACH, Q_DYNP, Q_HEAT, Q_TOTAL, Q_DECEL]);
            if let Some(k) = order.into_iter().find(|&k| !vals[k].is_finite()) {
                self.bad = Some((t, k, vals[k]));
            }
        }
    }

    /// The maximum of quantity `k` on [a, b] of the step's interpolant ([`golden_max`]).
    fn golden(&mut self, model: &Model<'_>, step: &DenseStep<'_, 4>, k: usize, a: f64, b: f64) {
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut vals = std::mem::take(&mut self.vg);
        let f = |t: f64| -> (f64, f64) {
            let y = step.interpolate(t);
            let h = model.quantities(t, &y, &mut loads, &mut vals);
            (vals[k], h)
        };
        let (t, v, h) = golden_max(f, a, b);
        self.tmp_loads = loads;
        self.vg = vals;
        self.candidate(k, v, t, h);
    }

    /// One accepted step: maxima (endpoint values, and a golden-section search where the
    /// one-sided finite-difference slopes at the two ends change sign from + to −), output
    /// samples, heat load. The slope at a step's start is the previous step's end slope (the
    /// solution is smooth inside a phase); only a phase's first step differences forward.
    fn step(&mut self, model: &Model<'_>, step: &DenseStep<'_, 4>, phase_end: f64) {
        let ts = step.t_start();
        let te = step.t_end();
        let h = te - ts;
        if h <= 0.0 {
            return;
        }
        let delta = 1e-6 * h;
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut va = std::mem::take(&mut self.va);
        let mut vb = std::mem::take(&mut self.vb);
        let mut vc = std::mem::take(&mut self.vc);
        if !self.slope_known {
            let ya = step.interpolate(ts + delta);
            model.quantities(ts + delta, &ya, &mut loads, &mut va);
            for ((r, a), p) in self.rising.iter_mut().zip(&va).zip(&self.prev_vals) {
                *r = a > p;
            }
            self.heat_slope = Some((va[Q_HEAT] - self.prev_vals[Q_HEAT]) / delta);
            self.slope_known = true;
        }
        let yb = step.interpolate(te - delta);
        model.quantities(te - delta, &yb, &mut loads, &mut vb);
        let alt_e = model.quantities(te, step.y_end(), &mut loads, &mut vc);
        self.tmp_loads = loads;
        // heat load: the corrected trapezoidal rule (Euler–Maclaurin with the end slopes,
        // fourth order like Simpson's): h/2·(f0 + f1) + h²/12·(f0' − f1')
        let q_start = self.heat_at.map_or(self.prev_vals[Q_HEAT], |(_, q)| q);
        let slope_e = (vc[Q_HEAT] - vb[Q_HEAT]) / delta;
        let slope_s = self.heat_slope.unwrap_or(slope_e);
        self.heat_load += 0.5 * h * (q_start + vc[Q_HEAT]) + h * h / 12.0 * (slope_s - slope_e);
        self.heat_slope = Some(slope_e);
        self.heat_at = Some((te, vc[Q_HEAT]));
        let g = model.planet.geometry(step.y_end());
        self.theta_ref = model.planet.unwrap(g.theta, self.theta_ref);
        self.check_finite(te, &vc);
        if self.bad.is_none() {
            self.last = (te, *step.y_end());
        }
        for k in 0..self.nq {
            if self.rising[k] && vc[k] < vb[k] {
                self.golden(model, step, k, ts, te);
            }
            self.candidate(k, vc[k], te, alt_e);
            self.rising[k] = vc[k] > vb[k];
        }
        // output samples on the grid t0 + i·dt inside (ts, te), and at te unless te ends the
        // phase (the phase's event row follows); none without rows to keep. The index starts
        // at most a rounding or two below the step: a few skips, bounded, and at most
        // MAX_TRAJECTORY_SAMPLES rows in all.
        if self.keep_rows {
            let dt = self.grid_dt;
            let mut i = ((ts - self.grid_t0) / dt).floor() as i64 + 1;
            let last_ok = te < phase_end - 1e-9;
            let mut skips = 0;
            while !self.overflow {
                let t = self.grid_t0 + i as f64 * dt;
                if t <= ts {
                    i = i.saturating_add(1);
                    skips += 1;
                    if skips > 8 {
                        break;
                    }
                    continue;
                }
                if t > te || (t >= te - 1e-12 && !last_ok) {
                    break;
                }
                let y = step.interpolate(t.min(te));
                self.push_row(t, &y);
                i = i.saturating_add(1);
            }
        }
        self.prev_vals.copy_from_slice(&vc);
        self.va = va;
        self.vb = vb;
        self.vc = vc;
    }
}

/// A state-dependent trigger condition of the armed stage.
#[derive(Clone, Copy, Debug)]
enum Cond {
    Altitude(f64),
    Mach(f64),
    DynamicPressure(f64),
}

/// Ground contact and the armed stage's conditions.
struct Events<'m, 'a> {
    model: &'m Model<'a>,
    ground: f64,
    conds: &'m [Cond],
}

impl EventSet<4> for Events<'_, '_> {
    fn len(&self) -> usize {
        1 + self.conds.len()
    }
    fn value(&self, index: usize, _t: f64, y: &State) -> f64 {
        if index == 0 {
            return self.model.altitude(y) - self.ground;
        }
        match self.conds[index - 1] {
            Cond::Altitude(a) => self.model.altitude(y) - a,
            Cond::Mach(m) => self.model.mach_q(y).0 - m,
            Cond::DynamicPressure(q) => self.model.mach_q(y).1 - q,
        }
    }
    fn direction(&self, _index: usize) -> Direction {
        Direction::Falling
    }
    fn action(&self, _index: usize) -> EventAction {
        EventAction::Stop
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Timer {
    Trigger(usize),
    LineStretch(usize),
    FullOpen(usize),
    DecayEnd(usize),
}

#[derive(Clone, Debug, Default)]
struct StageRt {
    trigger: Option<StateAt>,
    line_stretch: Option<StateAt>,
    full_open: Option<StateAt>,
    released: Option<f64>,
    inflation_time: Option<f64>,
    steady_at_open: Option<f64>,
}

/// Pending outcome of arming a trigger.
enum Armed {
    Now,
    Later { times: Vec<f64>, conds: Vec<Cond> },
}

struct Sim<'c> {
    case: &'c ParSimCase,
    planet: Planet,
    air: Air,
    canopies: Vec<CanopyAero<'c>>,
    mass: f64,
    t0: f64,
    t: f64,
    y: State,
    cfg: PhaseConfig,
    configs: Vec<PhaseConfig>,
    rt: Vec<StageRt>,
    timers: Vec<(f64, Timer)>,
    conds: Vec<Cond>,
    events: Vec<Event>,
    phases: Vec<String>,
    theta_ref: f64,
    /// Stages (k ≥ 1) whose altitude trigger was already true when they were armed.
    armed_now: Vec<usize>,
}

impl<'c> Sim<'c> {
    fn model(&self) -> Model<'_> {
        Model::new(
            &self.case.body,
            self.planet,
            &self.air,
            &self.canopies,
            self.mass,
            &self.cfg,
        )
    }

    /// The state reached for an error message: `(t, y)`, the last accepted state.
    fn reached_at(&self, (t, y): (f64, State)) -> StateReached {
        let m = self.model();
        let mut loads = vec![0.0; self.canopies.len()];
        let d = m.diag(t, &y, self.theta_ref, &mut loads);
        StateReached {
            time_s: t,
            altitude_m: d.altitude,
            range_m: self.planet.range(d.theta),
            speed_m_s: d.speed,
        }
    }

    fn diag_now(&self) -> (Diag, Vec<f64>) {
        let m = self.model();
        let mut loads = vec![0.0; self.canopies.len()];
        let d = m.diag(self.t, &self.y, self.theta_ref, &mut loads);
        (d, loads)
    }

    fn state_at(&self) -> StateAt {
        let (d, _) = self.diag_now();
        StateAt {
            time_s: d.t,
            altitude_m: d.altitude,
            range_m: self.planet.range(d.theta),
            speed_m_s: d.speed,
            flight_path_angle_deg: d.fpa_deg,
            mach: d.mach,
            dynamic_pressure_pa: d.q,
        }
    }

    fn event(&mut self, kind: &str, stage: Option<usize>) {
        let (d, _) = self.diag_now();
        self.events.push(Event {
            kind: kind.to_string(),
            stage: stage.map_or(String::new(), |k| self.case.stages[k].name.clone()),
            time_s: d.t,
            altitude_m: d.altitude,
            range_m: self.planet.range(d.theta),
            speed_m_s: d.speed,
            horizontal_speed_m_s: d.v_h,
            vertical_speed_m_s: d.v_v,
            flight_path_angle_deg: d.fpa_deg,
            mach: d.mach,
            dynamic_pressure_pa: d.q,
            density_kg_m3: d.rho,
            state: [self.y[0], self.y[1], self.y[2], self.y[3]],
        });
    }

    fn label(&mut self) -> u32 {
        let mut name = "free_fall".to_string();
        for (k, rt) in self.rt.iter().enumerate().rev() {
            if rt.trigger.is_some() {
                let s = &self.case.stages[k].name;
                name = match self.cfg.laws[k] {
                    AreaLaw::Off if rt.released.is_some() => format!("{s}_released"),
                    AreaLaw::Off => format!("{s}_deploying"),
                    AreaLaw::Ramp { .. } => format!("{s}_inflating"),
                    AreaLaw::Decay { .. } => format!("{s}_overinflated"),
                    AreaLaw::Open => format!("{s}_open"),
                };
                break;
            }
        }
        self.label_index(name)
    }

    fn label_index(&mut self, name: String) -> u32 {
        if let Some(i) = self.phases.iter().position(|p| *p == name) {
            i as u32
        } else {
            self.phases.push(name);
            (self.phases.len() - 1) as u32
        }
    }

    /// A trigger firing at time `at`: now if that has passed.
    fn arm_at(&self, at: f64) -> Armed {
        if at <= self.t {
            Armed::Now
        } else {
            Armed::Later {
                times: vec![at],
                conds: vec![],
            }
        }
    }

    fn arm_trigger(&self, trig: &Trigger, prev_time: f64) -> Armed {
        match trig {
            Trigger::AltitudeBelow { altitude_m } => {
                if self.model().altitude(&self.y) <= *altitude_m {
                    Armed::Now
                } else {
                    Armed::Later {
                        times: vec![],
                        conds: vec![Cond::Altitude(*altitude_m)],
                    }
                }
            }
            Trigger::TimeAfterRelease { time_s } => self.arm_at(self.t0 + time_s),
            Trigger::TimeAfterPrevious { time_s } => self.arm_at(prev_time + time_s),
            Trigger::MachBelow { mach } => Armed::Later {
                times: vec![],
                conds: vec![Cond::Mach(*mach)],
            },
            Trigger::DynamicPressureBelow {
                dynamic_pressure_pa,
            } => Armed::Later {
                times: vec![],
                conds: vec![Cond::DynamicPressure(*dynamic_pressure_pa)],
            },
            Trigger::FirstOf { triggers } => {
                let mut times = vec![];
                let mut conds = vec![];
                for t in triggers {
                    match self.arm_trigger(t, prev_time) {
                        Armed::Now => return Armed::Now,
                        Armed::Later { times: a, conds: c } => {
                            times.extend(a);
                            conds.extend(c);
                        }
                    }
                }
                Armed::Later { times, conds }
            }
        }
    }

    fn arm(&mut self, k: usize) -> Result<(), SimError> {
        let prev_time = if k == 0 {
            self.t0
        } else {
            self.rt[k - 1].trigger.map_or(self.t, |s| s.time_s)
        };
        match self.arm_trigger(&self.case.stages[k].trigger, prev_time) {
            Armed::Now => {
                if k > 0 && crate::warnings::has_altitude_condition(&self.case.stages[k].trigger) {
                    self.armed_now.push(k);
                }
                self.fire(k)
            }
            Armed::Later { times, conds } => {
                for at in times {
                    self.timers.push((at, Timer::Trigger(k)));
                }
                self.conds = conds;
                Ok(())
            }
        }
    }

    fn fire(&mut self, k: usize) -> Result<(), SimError> {
        self.rt[k].trigger = Some(self.state_at());
        self.event("trigger", Some(k));
        self.conds.clear();
        self.timers.retain(|(_, x)| *x != Timer::Trigger(k));
        let delay = self.case.stages[k].delay_s;
        if delay == 0.0 {
            self.line_stretch(k)?;
        } else {
            self.timers.push((self.t + delay, Timer::LineStretch(k)));
        }
        if k + 1 < self.case.stages.len() {
            self.arm(k + 1)?;
        }
        Ok(())
    }

    fn line_stretch(&mut self, k: usize) -> Result<(), SimError> {
        let stage = &self.case.stages[k];
        self.rt[k].line_stretch = Some(self.state_at());
        self.event("line_stretch", Some(k));
        if stage.release_previous && k > 0 {
            let p = k - 1;
            self.cfg.laws[p] = AreaLaw::Off;
            self.cfg.shocks[p] = None;
            self.timers.retain(|(_, x)| {
                !matches!(x, Timer::LineStretch(j) | Timer::FullOpen(j) | Timer::DecayEnd(j) if *j == p)
            });
            self.rt[p].released = Some(self.t);
            self.event("released", Some(p));
        }
        if let Some(a) = stage.body_alpha_after_deg {
            self.cfg.body_alpha = a;
        }
        if !self.case.body.drag_under_canopy {
            self.cfg.body_on = false;
        }
        match &stage.inflation {
            Inflation::Instant => {
                self.cfg.laws[k] = AreaLaw::Open;
                self.rt[k].inflation_time = Some(0.0);
                self.full_open(k);
            }
            Inflation::Paper {
                inflation_time_s,
                shock_load_factor,
            } => {
                self.cfg.laws[k] = AreaLaw::Ramp {
                    t0: self.t,
                    duration: *inflation_time_s,
                    exponent: 1.0,
                    peak: 1.0,
                };
                self.cfg.shocks[k] = Some(Shock {
                    t_line_stretch: self.t,
                    inflation_time: *inflation_time_s,
                    factor: *shock_load_factor,
                });
                self.rt[k].inflation_time = Some(*inflation_time_s);
                self.timers
                    .push((self.t + inflation_time_s, Timer::FullOpen(k)));
            }
            Inflation::FillTime {
                fill_time_s,
                fill_constant,
                exponent,
                overinflation,
            } => {
                let tf = match (fill_time_s, fill_constant) {
                    (Some(t), _) => *t,
                    (None, Some(n)) => {
                        let v = (self.y[2] * self.y[2] + self.y[3] * self.y[3]).sqrt();
                        if v <= 1e-9 {
                            return Err(SimError::FillTimeUndefined {
                                stage: stage.name.clone(),
                                speed_m_s: v,
                            });
                        }
                        crate::opening::fill_time_from_constant(*n, stage.nominal_diameter(), v)
                    }
                    (None, None) => 0.0,
                };
                self.cfg.laws[k] = AreaLaw::Ramp {
                    t0: self.t,
                    duration: tf,
                    exponent: *exponent,
                    peak: overinflation.as_ref().map_or(1.0, |o| o.factor),
                };
                self.rt[k].inflation_time = Some(tf);
                self.timers.push((self.t + tf, Timer::FullOpen(k)));
            }
        }
        Ok(())
    }

    fn full_open(&mut self, k: usize) {
        let st = self.state_at();
        self.rt[k].full_open = Some(st);
        self.rt[k].steady_at_open = Some(st.dynamic_pressure_pa * self.canopies[k].cds(st.mach));
        self.event("full_open", Some(k));
        match &self.case.stages[k].inflation {
            Inflation::FillTime {
                overinflation: Some(o),
                ..
            } if o.factor > 1.0 => {
                self.cfg.laws[k] = AreaLaw::Decay {
                    t0: self.t,
                    duration: o.decay_time_s,
                    from: o.factor,
                };
                self.timers
                    .push((self.t + o.decay_time_s, Timer::DecayEnd(k)));
            }
            _ => self.cfg.laws[k] = AreaLaw::Open,
        }
    }

    /// Runs every timer due at the current time (in time order, then insertion order).
    fn process_timers(&mut self) -> Result<(), SimError> {
        loop {
            let due = self
                .timers
                .iter()
                .enumerate()
                .filter(|(_, (at, _))| *at <= self.t + 1e-9)
                .min_by(|a, b| a.1.0.total_cmp(&b.1.0).then(a.0.cmp(&b.0)))
                .map(|(i, _)| i);
            let Some(i) = due else { return Ok(()) };
            let (_, timer) = self.timers.remove(i);
            match timer {
                Timer::Trigger(k) => self.fire(k)?,
                Timer::LineStretch(k) => self.line_stretch(k)?,
                Timer::FullOpen(k) => self.full_open(k),
                Timer::DecayEnd(k) => {
                    self.cfg.laws[k] = AreaLaw::Open;
                    self.event("overinflation_end", Some(k));
                }
            }
        }
    }
}

/// The result of one run (one mass).
pub(crate) struct RunData {
    pub rows: Vec<RawRow>,
    pub configs: Vec<PhaseConfig>,
    pub phases: Vec<String>,
    pub events: Vec<Event>,
    pub summary: Summary,
}

/// Runs the (validated) case in the resolved atmosphere `air` with the body mass multiplied by
/// `mass_factor`.
pub(crate) fn run_once(
    case: &ParSimCase,
    air: Air,
    mass_factor: f64,
    keep_rows: bool,
    budget: &mut Budget,
) -> Result<RunData, SimError> {
    let ig = &case.integration;
    let planet = planet_of(case);
    let init = &case.initial;
    let y0 = planet.initial_state(
        init.altitude_m,
        init.range_m,
        init.speed_m_s,
        init.flight_path_angle_deg.to_radians(),
    );
    let n = case.stages.len();
    let canopies = canopies_of(case);
    let theta0 = planet.geometry(&y0).theta;
    let mut sim = Sim {
        case,
        planet,
        air,
        canopies,
        mass: case.body.mass_kg * mass_factor,
        t0: init.time_s,
        t: init.time_s,
        y: y0,
        cfg: PhaseConfig {
            laws: vec![AreaLaw::Off; n],
            shocks: vec![None; n],
            body_on: true,
            body_alpha: case.body.alpha_deg,
        },
        configs: Vec::new(),
        rt: vec![StageRt::default(); n],
        timers: Vec::new(),
        conds: Vec::new(),
        events: Vec::new(),
        phases: Vec::new(),
        theta_ref: theta0,
        armed_now: Vec::new(),
    };
    let mut rec = Recorder::new(n, keep_rows, init.time_s, ig.output_step_s, theta0);
    if keep_rows {
        let est = ((ig.max_time_s.min(3600.0)) / ig.output_step_s) as usize;
        rec.rows.reserve(est.min(200_000));
    }
    let initial_state = sim.state_at();
    sim.event("release", None);
    if n > 0 {
        sim.arm(0)?;
    }
    let t_limit = init.time_s + ig.max_time_s;
    let mut stats = RunStats::default();
    let ground = case.ground_altitude_m;
    let landing_state: State;
    let mut h_initial: Option<f64> = None;
    loop {
        sim.theta_ref = rec.theta_ref;
        rec.phase = sim.label();
        if keep_rows {
            sim.configs.push(sim.cfg.clone());
            rec.config = (sim.configs.len() - 1) as u32;
        }
        let model = sim.model();
        rec.point(&model, sim.t, &sim.y);
        let t_end = sim.timers.iter().map(|(at, _)| *at).fold(t_limit, f64::min);
        let transient = sim
            .cfg
            .laws
            .iter()
            .filter_map(|l| l.transient_duration())
            .fold(f64::INFINITY, f64::min);
        let h_max = if transient.is_finite() {
            (ig.max_step_inflation_fraction * transient).min(ig.max_step_free_fall_s)
        } else {
            ig.max_step_free_fall_s
        };
        let remaining = budget.remaining_steps();
        if remaining == 0 {
            return Err(SimError::BudgetExceeded {
                limit: budget.step_limit(),
                phase: sim.phases[rec.phase as usize].clone(),
                time_s: rec.last.0,
                reached: sim.reached_at(rec.last),
            });
        }
        let mut options = Options::<4>::new(ig.rtol, ig.atol)
            .with_h_max(h_max)
            .with_max_steps(usize::try_from(remaining).unwrap_or(usize::MAX))
            .with_deadline(budget.deadline);
        if let Some(h) = h_initial {
            options = options.with_h_initial(h.min(h_max).min(t_end - sim.t).max(1e-9));
        }
        let mut solver = Dopri5::new(options);
        let conds = sim.conds.clone();
        let events = Events {
            model: &model,
            ground,
            conds: &conds,
        };
        let mut last_h = 0.0;
        let result = solver.integrate(&model, sim.t, sim.y, t_end, &events, |s| {
            last_h = s.t_end() - s.t_start();
            rec.step(&model, s, t_end);
        });
        let air_error = model.air_error.get();
        let air_message = model.air_message.borrow().clone();
        drop(model);
        let phase = || sim.phases[rec.phase as usize].clone();
        if let Some((t, k, value)) = rec.bad {
            return Err(SimError::NonFinite {
                quantity: quantity_name(case, k),
                value,
                phase: phase(),
                time_s: t,
                reached: sim.reached_at(rec.last),
            });
        }
        if let Err(OdeError::NonFinite { t, component, .. }) = &result {
            return Err(SimError::NonFinite {
                quantity: format!(
                    "state or derivative {}",
                    STATE_NAMES.get(*component).copied().unwrap_or("component")
                ),
                value: f64::NAN,
                phase: phase(),
                time_s: *t,
                reached: sim.reached_at(rec.last),
            });
        }
        if let Some(h) = air_error {
            if !h.is_finite() {
                return Err(SimError::NonFinite {
                    quantity: "altitude".to_string(),
                    value: h,
                    phase: phase(),
                    time_s: rec.last.0,
                    reached: sim.reached_at(rec.last),
                });
            }
            return Err(SimError::Atmosphere {
                altitude_m: h,
                message: air_message,
                reached: sim.reached_at(rec.last),
            });
        }
        if rec.overflow {
            return Err(SimError::OutputTooLarge {
                limit: MAX_TRAJECTORY_SAMPLES,
                phase: phase(),
                time_s: rec.rows.last().map_or(rec.last.0, |r| r.t),
            });
        }
        let sol = match result {
            Ok(s) => s,
            Err(e) => {
                let limit = match e {
                    OdeError::TooManySteps { .. } => Some(budget.step_limit()),
                    OdeError::DeadlineExceeded { .. } => Some(budget.wall_limit()),
                    _ => None,
                };
                return Err(match limit {
                    Some(limit) => SimError::BudgetExceeded {
                        limit,
                        phase: phase(),
                        time_s: rec.last.0,
                        reached: sim.reached_at(rec.last),
                    },
                    None => SimError::Integration {
                        phase: phase(),
                        source: e,
                        reached: sim.reached_at(rec.last),
                    },
                });
            }
        };
        budget.used_steps += sol.stats.steps();
        stats.rhs_evaluations += sol.stats.rhs_evaluations;
        stats.accepted_steps += sol.stats.accepted_steps;
        stats.rejected_steps += sol.stats.rejected_steps;
        stats.phases += 1;
        if last_h > 0.0 {
            h_initial = Some(last_h);
        }
        sim.t = sol.t;
        sim.y = sol.y;
        sim.theta_ref = rec.theta_ref;
        match sol.stop {
            StopReason::Event(hit) => {
                sim.t = hit.t;
                sim.y = hit.y;
                if hit.index == 0 {
                    landing_state = hit.y;
                    break;
                }
                // the armed stage's condition fired
                let armed = sim.rt.iter().position(|r| r.trigger.is_none()).unwrap_or(0);
                sim.fire(armed)?;
            }
            StopReason::ReachedEnd => {
                let due = sim.timers.iter().any(|(at, _)| *at <= sim.t + 1e-9);
                if !due {
                    return Err(SimError::NoLanding {
                        max_time_s: ig.max_time_s,
                        reached: sim.reached_at(rec.last),
                    });
                }
                sim.process_timers()?;
            }
        }
    }
    // landing row
    sim.y = landing_state;
    let land_label = sim.label_index("landed".to_string());
    rec.phase = land_label;
    let model = sim.model();
    rec.point(&model, sim.t, &sim.y);
    drop(model);
    sim.theta_ref = rec.theta_ref;
    sim.event("landing", None);
    let (dl, _) = sim.diag_now();
    let landing = Landing {
        time_s: sim.t,
        speed_m_s: dl.speed,
        range_m: sim.planet.range(dl.theta),
        vertical_speed_m_s: dl.v_v,
        horizontal_speed_m_s: dl.v_h,
        flight_path_angle_deg: dl.fpa_deg,
    };
    let best = &rec.best;
    let at = |k: usize| At {
        time_s: best[k].t,
        altitude_m: best[k].altitude,
    };
    let mut stages = Vec::with_capacity(n);
    let mut all_pass = true;
    for (k, s) in case.stages.iter().enumerate() {
        let rt = &sim.rt[k];
        let deployed = rt.trigger.is_some();
        let peak = if rt.line_stretch.is_some() {
            let b = best[Q_STAGE0 + k];
            Some(PeakForce {
                force_n: b.value,
                time_s: b.t,
                altitude_m: b.altitude,
            })
        } else {
            None
        };
        let env = &s.envelope;
        let max_force = env.max_force_n.map(|limit| {
            let value = peak.map_or(0.0, |p| p.force_n);
            LimitCheck {
                value,
                limit,
                margin: 1.0 - value / limit,
                pass: value <= limit && rt.line_stretch.is_some(),
            }
        });
        let range_check = |r: &crate::case::Range, value: f64| {
            let low = if r.min > 0.0 {
                value / r.min - 1.0
            } else {
                f64::INFINITY
            };
            let high = 1.0 - value / r.max;
            RangeCheck {
                value,
                min: r.min,
                max: r.max,
                margin: low.min(high),
                pass: value >= r.min && value <= r.max,
            }
        };
        // A range on a value at line stretch; a stage that never reached it fails.
        let at_line_stretch = |r: &Option<crate::case::Range>, value: Option<f64>| {
            r.as_ref().map(|r| match value {
                Some(v) => range_check(r, v),
                None => RangeCheck {
                    value: 0.0,
                    min: r.min,
                    max: r.max,
                    margin: -1.0,
                    pass: false,
                },
            })
        };
        let ls = rt.line_stretch.as_ref();
        let dynamic_pressure = at_line_stretch(
            &env.dynamic_pressure_pa,
            ls.map(|ls| ls.dynamic_pressure_pa),
        );
        let mach = at_line_stretch(&env.mach, ls.map(|ls| ls.mach));
        let pass = rt.line_stretch.is_some()
            && max_force.is_none_or(|c| c.pass)
            && dynamic_pressure.is_none_or(|c| c.pass)
            && mach.is_none_or(|c| c.pass);
        all_pass &= pass;
        stages.push(StageSummary {
            name: s.name.clone(),
            deployed,
            deploy: rt.trigger,
            line_stretch: rt.line_stretch,
            full_open: rt.full_open,
            line_length_m: s.line_length_m,
            inflation_time_s: rt.inflation_time,
            released_time_s: rt.released,
            peak_force: peak,
            steady_force_at_full_open_n: rt.steady_at_open,
            envelope: EnvelopeResult {
                pass,
                max_force,
                dynamic_pressure,
                mach,
            },
        });
    }
    let warnings = run_warnings(&RunFacts {
        case,
        air: &sim.air,
        mass_kg: sim.mass,
        landing_speed_m_s: landing.speed_m_s,
        opened: sim.rt.iter().map(|r| r.full_open.is_some()).collect(),
        deployed: sim.rt.iter().map(|r| r.trigger.is_some()).collect(),
        armed_now: &sim.armed_now,
    });
    let summary = Summary {
        case_name: case.name.clone(),
        initial: InitialSummary {
            time_s: initial_state.time_s,
            altitude_m: initial_state.altitude_m,
            range_m: initial_state.range_m,
            speed_m_s: initial_state.speed_m_s,
            flight_path_angle_deg: init.flight_path_angle_deg,
            mass_kg: sim.mass,
        },
        landing,
        max_speed: MaxSpeed {
            speed_m_s: best[Q_SPEED].value,
            time_s: best[Q_SPEED].t,
            altitude_m: best[Q_SPEED].altitude,
        },
        max_mach: best[Q_MACH].value,
        max_mach_at: at(Q_MACH),
        max_dynamic_pressure_pa: best[Q_DYNP].value,
        max_dynamic_pressure_at: at(Q_DYNP),
        max_heat_flux_w_m2: best[Q_HEAT].value,
        max_heat_flux_at: at(Q_HEAT),
        heat_load_j_m2: rec.heat_load,
        max_deceleration_g: best[Q_DECEL].value,
        max_deceleration_at: at(Q_DECEL),
        max_body_drag_n: best[Q_BODY].value,
        max_total_force_n: best[Q_TOTAL].value,
        stages,
        envelope_pass: all_pass,
        stats,
        mass_variants: Vec::new(),
        warnings,
    };
    // Every number of the outputs finite: the events, then the summary (its maxima, margins,
    // stage states).
    let landed = || sim.phases.last().cloned().unwrap_or_default();
    for e in &sim.events {
        if let Some((path, value)) = first_non_finite(e) {
            return Err(SimError::NonFinite {
                quantity: format!("{path} of the `{}` event", e.kind),
                value,
                phase: landed(),
                time_s: e.time_s,
                reached: sim.reached_at(rec.last),
            });
        }
    }
    if let Some((path, value)) = first_non_finite(&summary) {
        return Err(SimError::NonFinite {
            quantity: format!("summary field {path}"),
            value,
            phase: landed(),
            time_s: sim.t,
            reached: sim.reached_at(rec.last),
        });
    }
    Ok(RunData {
        rows: rec.rows,
        configs: sim.configs,
        phases: sim.phases,
        events: sim.events,
        summary,
    })
}

/// Derives the trajectory columns of recorded rows (the columns of [`crate::RunOutput`]).
pub(crate) fn materialize(
    case: &ParSimCase,
    air: &Air,
    mass: f64,
    configs: &[PhaseConfig],
    raw: &[RawRow],
) -> (Vec<Row>, Vec<f64>) {
    let n = case.stages.len();
    let planet = planet_of(case);
    let canopies = canopies_of(case);
    let models: Vec<Model<'_>> = configs
        .iter()
        .map(|c| Model::new(&case.body, planet, air, &canopies, mass, c))
        .collect();
    let mut rows = Vec::with_capacity(raw.len());
    let mut loads = Vec::with_capacity(raw.len() * n);
    let mut buf = vec![0.0; n];
    let mut theta_ref = raw
        .first()
        .map_or(0.0, |r| planet.geometry(&State::from(r.y)).theta);
    for r in raw {
        let Some(model) = models.get(r.config as usize) else {
            continue;
        };
        let d = model.diag(r.t, &State::from(r.y), theta_ref, &mut buf);
        theta_ref = d.theta;
        rows.push(Row {
            d,
            range: planet.range(d.theta),
            phase: r.phase,
        });
        loads.extend_from_slice(&buf);
    }
    (rows, loads)
}

fn planet_of(case: &ParSimCase) -> Planet {
    match case.earth.model {
        EarthModel::Spherical => Planet::Spherical {
            radius: case.earth.radius_m,
            mu: case.earth.mu_m3_s2,
        },
        EarthModel::Flat => Planet::Flat {
            g: case.earth.flat_g_m_s2,
        },
    }
}

fn canopies_of(case: &ParSimCase) -> Vec<CanopyAero<'_>> {
    case.stages
        .iter()
        .map(|s| CanopyAero {
            cds0: s.cd0 * s.nominal_area_m2(),
            mach_factor: s.cd_mach_factor.as_ref(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    //! Runs past validation: cases `validate` rejects must still end, and end cleanly.
    use super::*;

    fn stratos3() -> ParSimCase {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/stratos3_alpha0.ron");
        match ParSimCase::from_path(&p) {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        }
    }

    fn run_unchecked(case: &ParSimCase) -> Result<RunData, SimError> {
        let air = match Air::new(&case.atmosphere, None) {
            Ok(a) => a,
            Err(e) => panic!("{e}"),
        };
        run_once(case, air, 1.0, true, &mut Budget::start(&case.budget))
    }

    /// A bracket whose tolerance cannot be reached (two adjacent doubles: 1e-7 of their
    /// distance is below their spacing) used to loop for ever.
    #[test]
    fn golden_search_ends_when_its_tolerance_underflows() {
        let a = 1.0_f64;
        let b = a.next_up();
        let (t, v, _) = golden_max(|t| (-(t - a).powi(2), 0.0), a, b);
        assert!(t == a || t == b);
        assert!(v <= 0.0);
        let (t, v, h) = golden_max(|t| (1.0 - (t - 0.3).powi(2), 7.0), 0.0, 1.0);
        assert!((t - 0.3).abs() < 1e-7 && (v - 1.0).abs() < 1e-14 && h == 7.0);
        // a zero-width bracket and a non-finite one end too
        assert_eq!(golden_max(|_| (1.0, 0.0), 5.0, 5.0).1, 1.0);
        let _ = golden_max(|t| (t, 0.0), 0.0, f64::INFINITY);
    }

    /// Issue 11's hang: `earth.radius_m: 1e-300`. The run must end (an error or a result)
    /// within its wall-clock budget, not loop in the maxima search.
    #[test]
    fn a_planet_of_1e_300_m_ends() {
        let mut case = stratos3();
        case.earth.radius_m = 1e-300;
        case.budget.max_wall_time_s = 5.0;
        let t0 = Instant::now();
        let r = run_unchecked(&case);
        assert!(t0.elapsed().as_secs_f64() < 30.0);
        if let Ok(d) = r {
            assert!(first_non_finite(&d.summary).is_none());
        }
    }

    /// Issue 11's `shock_load_factor: 1e308` on the main: the peak load overflows; the run
    /// fails naming the load, in the main's inflation, instead of printing "peak inf kN".
    #[test]
    fn a_shock_factor_of_1e308_fails_naming_the_load() {
        let mut case = stratos3();
        let Inflation::Paper {
            shock_load_factor, ..
        } = &mut case.stages[1].inflation
        else {
            panic!("the example's main uses the paper model")
        };
        *shock_load_factor = 1e308;
        match run_unchecked(&case) {
            Err(SimError::NonFinite {
                quantity,
                phase,
                time_s,
                value,
                reached,
            }) => {
                assert_eq!(quantity, "force_main_N");
                assert_eq!(phase, "main_inflating");
                assert!(value.is_infinite());
                assert!(time_s > 200.0 && time_s < 400.0, "{time_s}");
                assert!(reached.time_s <= time_s && reached.time_s > 200.0);
            }
            Err(e) => panic!("expected NonFinite, got {e}"),
            Ok(_) => panic!("expected NonFinite, got a result"),
        }
    }

    /// Issue 11's `mass_kg: 1e-308`: the state overflows on the first steps; the error says
    /// so (not "atmosphere model failed at altitude inf m").
    #[test]
    fn a_mass_of_1e_308_kg_fails_as_non_finite() {
        let mut case = stratos3();
        case.body.mass_kg = 1e-308;
        match run_unchecked(&case) {
            Err(e @ SimError::NonFinite { .. }) => {
                let msg = e.to_string();
                assert!(msg.starts_with("non-finite "), "{msg}");
                assert!(msg.contains("in phase `free_fall`"), "{msg}");
            }
            Err(e) => panic!("expected NonFinite, got {e}"),
            Ok(_) => panic!("expected NonFinite, got a result"),
        }
    }

    /// The row cap: a run that would record more rows fails when it reaches the limit.
    #[test]
    fn the_trajectory_stops_at_its_row_limit() {
        let mut case = stratos3();
        case.integration.output_step_s = 1e-4;
        match run_unchecked(&case) {
            Err(SimError::OutputTooLarge { limit, time_s, .. }) => {
                assert_eq!(limit, MAX_TRAJECTORY_SAMPLES);
                // One row every 1e-4 s (and a few at events) until the cap.
                let expected = MAX_TRAJECTORY_SAMPLES as f64 * 1e-4;
                assert!((time_s - expected).abs() < 0.01, "{time_s} vs {expected}");
            }
            Err(e) => panic!("expected OutputTooLarge, got {e}"),
            Ok(_) => panic!("expected OutputTooLarge, got a result"),
        }
    }
}
