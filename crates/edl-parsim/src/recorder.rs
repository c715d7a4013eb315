//! The recorder of a run: output rows on the `output_step_s` grid, the maxima found on every
//! accepted step's dense output, and the heat load.
//!
//! Maxima: every step's end value is a candidate. Where the step-end samples of a quantity
//! rise and then fall (v₍ₙ₋₁₎ < vₙ > v₍ₙ₊₁₎), a search on the interpolants of the two steps
//! between t₍ₙ₋₁₎ and t₍ₙ₊₁₎ ([`crate::max_search`], Brent's method) locates the interior
//! maximum (to 1e-7 of the bracket). At a phase's ends, where the samples stop, the one-sided
//! finite differences over 1e-6 of the step give the direction instead: a quantity rising at
//! the phase's start counts as risen into it, and one that rose into the phase's end but is
//! falling there has its maximum searched on the last step. No quantity is evaluated between
//! samples except at the phases' ends and in the searches.
//!
//! Heat load: the end-corrected trapezoidal rule h/2·(q̇₀ + q̇₁) + h²/12·(q̇₀' − q̇₁') per
//! step (Euler–Maclaurin: the integral of the cubic Hermite interpolant), the slopes q̇' at
//! the steps' ends inside a phase those of the cubic through the four samples around each end
//! (two before it, one after; the parabola through three after a phase's first step), at the
//! phase's ends the one-sided differences (test `heat_load_converges`: within 1e-4 of a
//! tight-tolerance run).
//!
//! The recorder never stores more than [`MAX_TRAJECTORY_SAMPLES`] rows; the first non-finite
//! quantity is remembered for the error.
//!
//! Downrange: the unwrapped angle needs a reference within half a turn. It is computed at every
//! phase start and at the step ends where the planet-fixed position may have moved by a tenth
//! of its distance ρ from the centre in the great circle's plane since the last computation
//! (|Δr| + ω·|Δt|·|r| > ρ/10, so less than 0.101 rad in between:
//! [`edl_core::planet::Downrange::angle_and_radius`]), and at the last step end whenever the
//! run reads it ([`Recorder::theta_reference`]): the same unwrapped angles as a computation at
//! every step end, for one atan2 per tenth of ρ travelled instead of one per step.

use edl_ode::{DenseStep, StoredStep};

use crate::max_search::{Point, brent_max};

use nalgebra::{SVector, Vector3};

use crate::geometry::Geometry;
use crate::model::{
    NO_CANOPY, Q_BODY, Q_DECEL, Q_DYNP, Q_HEAT, Q_MACH, Q_SPEED, Q_STAGE0, Q_TOTAL, RawRow, State,
    position,
};
use crate::output::MAX_TRAJECTORY_SAMPLES;
use crate::phase_system::PhaseSystem;

/// Maxima bookkeeping: value, time, altitude.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Best {
    pub(crate) value: f64,
    pub(crate) t: f64,
    pub(crate) altitude: f64,
}

impl Best {
    /// `value` at (t, altitude) becomes the maximum if it is larger.
    #[inline]
    fn offer(&mut self, value: f64, t: f64, altitude: f64) {
        if value > self.value {
            *self = Best { value, t, altitude };
        }
    }
}

/// A recorded row: the body's state, and the canopy's (pushed to `canopy_rows`) while it is
/// a mass of its own.
#[inline]
fn raw_row<const N: usize, M: PhaseSystem<N>>(
    model: &M,
    t: f64,
    y: &SVector<f64, N>,
    phase: u32,
    config: u32,
    canopy_rows: &mut Vec<[f64; 6]>,
) -> RawRow {
    let b = model.body_state(y);
    let canopy = match model.canopy_state(y) {
        Some(c) => {
            canopy_rows.push([c[0], c[1], c[2], c[3], c[4], c[5]]);
            (canopy_rows.len() - 1) as u32
        }
        None => NO_CANOPY,
    };
    RawRow {
        t,
        y: [b[0], b[1], b[2], b[3], b[4], b[5]],
        phase,
        config,
        canopy,
    }
}

/// Records rows, maxima (on the dense output) and the heat load.
pub(crate) struct Recorder {
    pub(crate) nq: usize,
    pub(crate) best: Vec<Best>,
    /// Each stage's load maxima per transition (its opening, then one per disreef:
    /// [`crate::reefing`]), offered the same candidates as its maximum in `best`.
    pub(crate) stage_peaks: Vec<Vec<Best>>,
    /// Each stage's transition in progress: its index in `stage_peaks`.
    transition_of_stage: Vec<usize>,
    /// The quantities at the last sample (phase start or step end), and its altitude.
    pub(crate) prev_vals: Vec<f64>,
    prev_altitude: f64,
    /// The quantities at the sample before that in the same phase, and its altitude.
    older_vals: Vec<f64>,
    older_altitude: f64,
    /// The last step's heat load correction, waiting for its end slope.
    heat_pending: Option<HeatPending>,
    pub(crate) heat_load: f64,
    /// The unwrapped downrange angle at `theta_anchor` (read through
    /// [`Recorder::theta_reference`]).
    theta_ref: f64,
    /// Where `theta_ref` was computed: (time, ECI position, ρ/10).
    theta_anchor: (f64, Vector3<f64>, f64),
    /// A later step end whose angle was not computed (within ρ/10 of the anchor).
    theta_pending: Option<(f64, Vector3<f64>)>,
    pub(crate) keep_rows: bool,
    pub(crate) rows: Vec<RawRow>,
    /// The canopy's states of the rows with one ([`RawRow::canopy`]).
    pub(crate) canopy_rows: Vec<[f64; 6]>,
    /// The stage on elastic lines past line stretch whose first load maximum is its snatch
    /// load (until that is found), and whose later maxima are inflation peaks.
    watch: Option<usize>,
    /// Each stage's snatch load: the first maximum of its line tension after line stretch.
    pub(crate) snatch: Vec<Option<Best>>,
    /// Each stage's largest tension maximum after the snatch while its lines are elastic.
    pub(crate) inflation_peak: Vec<Option<Best>>,
    /// Index of the current phase configuration (for the rows).
    pub(crate) config: u32,
    pub(crate) grid_t0: f64,
    pub(crate) grid_dt: f64,
    pub(crate) phase: u32,
    pub(crate) tmp_loads: Vec<f64>,
    pub(crate) va: Vec<f64>,
    pub(crate) vb: Vec<f64>,
    pub(crate) vc: Vec<f64>,
    pub(crate) vg: Vec<f64>,
    /// d(heat flux)/dt at the phase's start (its forward difference).
    heat_slope: f64,
    pub(crate) rising: Vec<bool>,
    pub(crate) slope_known: bool,
    /// The last accepted state (time, state) before any non-finite value: the "last good
    /// state" of error messages.
    pub(crate) last: (f64, State),
    /// The first non-finite quantity seen: (time, quantity index, value).
    pub(crate) bad: Option<(f64, usize, f64)>,
    /// The trajectory reached [`MAX_TRAJECTORY_SAMPLES`] rows.
    pub(crate) overflow: bool,
}

impl Recorder {
    /// A recorder for stages of `transitions[k]` transitions each (1 + their reefing steps).
    pub(crate) fn new(
        transitions: &[usize],
        keep_rows: bool,
        grid_t0: f64,
        grid_dt: f64,
        theta0: f64,
    ) -> Self {
        let n_stages = transitions.len();
        let nq = Q_STAGE0 + n_stages;
        let none = Best {
            value: f64::NEG_INFINITY,
            t: grid_t0,
            altitude: 0.0,
        };
        Recorder {
            nq,
            best: vec![none; nq],
            stage_peaks: transitions.iter().map(|&n| vec![none; n]).collect(),
            transition_of_stage: vec![0; n_stages],
            prev_vals: vec![0.0; nq],
            prev_altitude: 0.0,
            older_vals: vec![0.0; nq],
            older_altitude: 0.0,
            heat_pending: None,
            heat_load: 0.0,
            theta_ref: theta0,
            theta_anchor: (grid_t0, Vector3::repeat(f64::NAN), f64::NAN),
            theta_pending: None,
            keep_rows,
            rows: Vec::new(),
            canopy_rows: Vec::new(),
            watch: None,
            snatch: vec![None; n_stages],
            inflation_peak: vec![None; n_stages],
            config: 0,
            grid_t0,
            grid_dt,
            phase: 0,
            tmp_loads: vec![0.0; n_stages],
            va: vec![0.0; nq],
            vb: vec![0.0; nq],
            vc: vec![0.0; nq],
            vg: vec![0.0; nq],
            heat_slope: 0.0,
            rising: vec![false; nq],
            slope_known: false,
            last: (grid_t0, State::zeros()),
            bad: None,
            overflow: false,
        }
    }

    #[inline]
    fn candidate(&mut self, k: usize, v: f64, t: f64, altitude: f64) {
        self.best[k].offer(v, t, altitude);
        if let Some(s) = k.checked_sub(Q_STAGE0) {
            self.stage_peaks[s][self.transition_of_stage[s]].offer(v, t, altitude);
        }
    }

    /// Each stage's transition in progress from now on (its disreefs so far).
    pub(crate) fn set_transitions(&mut self, transitions: impl Iterator<Item = usize>) {
        for (slot, j) in self.transition_of_stage.iter_mut().zip(transitions) {
            *slot = j;
        }
    }

    /// Stage `s`'s lines are elastic and stretched from now on (`Some`), or no longer.
    pub(crate) fn watch_lines(&mut self, s: Option<usize>) {
        self.watch = s;
    }

    /// A located maximum of quantity `k`: a stage on elastic lines' snatch, or a later peak.
    #[inline]
    fn located(&mut self, k: usize, best: Best) {
        let Some(s) = self.watch.filter(|&s| k == Q_STAGE0 + s) else {
            return;
        };
        if self.snatch[s].is_none() {
            self.snatch[s] = Some(best);
        } else if self.inflation_peak[s].is_none_or(|p| best.value > p.value) {
            self.inflation_peak[s] = Some(best);
        }
    }

    /// Stage `s`'s maximum load over its transition `j`: (value, time, altitude).
    pub(crate) fn stage_peak(&self, s: usize, j: usize) -> Best {
        self.stage_peaks[s][j]
    }

    #[inline]
    fn push_row<const N: usize, M: PhaseSystem<N>>(
        &mut self,
        model: &M,
        t: f64,
        y: &SVector<f64, N>,
    ) {
        if self.keep_rows {
            if self.rows.len() >= MAX_TRAJECTORY_SAMPLES {
                self.overflow = true;
                return;
            }
            // No finite check here: a row is interpolated between accepted states, which
            // edl-ode checks (`OdeError::NonFinite`), and the trajectory writer refuses any
            // non-finite value of the columns derived from it.
            let row = raw_row(model, t, y, self.phase, self.config, &mut self.canopy_rows);
            self.rows.push(row);
        }
    }

    /// A phase start (or the landing): a row, candidates for the maxima, the heat load.
    pub(crate) fn point<const N: usize, M: PhaseSystem<N>>(
        &mut self,
        model: &M,
        t: f64,
        y: &SVector<f64, N>,
    ) {
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut vals = std::mem::take(&mut self.prev_vals);
        let altitude = model.quantities(t, y, &mut loads, &mut vals);
        for (k, &v) in vals.iter().enumerate() {
            self.candidate(k, v, t, altitude);
        }
        self.check_finite(t, &vals);
        let body = model.body_state(y);
        if self.bad.is_none() {
            self.last = (t, body);
        }
        self.heat_pending = None;
        self.theta_reference(model.geo());
        self.set_theta(model.geo(), t, &position(&body));
        self.push_row(model, t, y);
        self.tmp_loads = loads;
        self.prev_vals = vals;
        self.prev_altitude = altitude;
        self.slope_known = false;
    }

    /// The unwrapped downrange angle at the last phase start or step end: the reference for
    /// the next angle (module documentation).
    pub(crate) fn theta_reference(&mut self, geo: &Geometry) -> f64 {
        if let Some((t, r)) = self.theta_pending {
            self.set_theta(geo, t, &r);
        }
        self.theta_ref
    }

    /// The angle at (t, r) next to the current reference, as the new reference and anchor.
    fn set_theta(&mut self, geo: &Geometry, t: f64, r: &Vector3<f64>) {
        let (angle, rho) = geo.downrange_angle_and_radius(t, r, self.theta_ref);
        self.theta_ref = angle;
        self.theta_anchor = (t, *r, 0.1 * rho);
        self.theta_pending = None;
    }

    /// A step end at (t, r): its angle now if the position may have moved ρ/10 from the
    /// anchor (planet-fixed: the rotation moves it by at most ω·|Δt|·|r|), else later.
    #[inline]
    fn follow_downrange(&mut self, geo: &Geometry, t: f64, r: &Vector3<f64>) {
        let (ta, ra, slack) = self.theta_anchor;
        let moved = (r - ra).norm() + geo.planet.omega_rad_s() * (t - ta).abs() * ra.norm();
        if moved <= slack {
            self.theta_pending = Some((t, *r));
        } else {
            self.set_theta(geo, t, r);
        }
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

    /// The maximum of quantity `k` on [a, b] of the interpolant `state_at` ([`brent_max`]).
    fn search_max<const N: usize, M: PhaseSystem<N>>(
        &mut self,
        model: &M,
        state_at: impl Fn(f64) -> SVector<f64, N>,
        k: usize,
        a: f64,
        b: f64,
        known: Option<[Point; 3]>,
    ) {
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut vals = std::mem::take(&mut self.vg);
        let f = |t: f64| -> (f64, f64) {
            let h = model.quantities(t, &state_at(t), &mut loads, &mut vals);
            (vals[k], h)
        };
        let (t, v, h) = brent_max(f, a, b, known);
        self.tmp_loads = loads;
        self.vg = vals;
        self.candidate(k, v, t, h);
        self.located(
            k,
            Best {
                value: v,
                t,
                altitude: h,
            },
        );
    }

    /// The heat load of a step from `ts` to `te` ending at heat flux `q_end`: its trapezoid
    /// now, and the end correction of the step before it, whose end slope the samples around
    /// that end now give (module docs); this step's correction waits for the next sample or
    /// the phase's end ([`Recorder::finish_phase`]).
    fn heat_step(&mut self, ts: f64, te: f64, q_end: f64) {
        let (before, s_start, q_start) = match self.heat_pending.take() {
            Some(p) => {
                // the cubic through the sample before the step (if any), its ends and this end
                let s1 = match p.before {
                    Some((t, q)) => lagrange_slope([t, p.t0, p.t1, te], [q, p.q0, p.q1, q_end], 2),
                    None => lagrange_slope([p.t0, p.t1, te], [p.q0, p.q1, q_end], 1),
                };
                self.heat_load += heat_correction(p.t1 - p.t0, p.s0, s1);
                (Some((p.t0, p.q0)), s1, p.q1)
            }
            None => (None, self.heat_slope, self.prev_vals[Q_HEAT]),
        };
        self.heat_load += 0.5 * (te - ts) * (q_start + q_end);
        self.heat_pending = Some(HeatPending {
            before,
            t0: ts,
            q0: q_start,
            s0: s_start,
            t1: te,
            q1: q_end,
        });
    }

    /// One accepted step (`previous`: the phase's step before it, if any): maxima, output
    /// samples, heat load.
    ///
    /// Maxima: every step end's value is a candidate. A quantity that rose into the step's
    /// start (its value there above the sample before, or at a phase's start its forward
    /// difference positive) and ends the step lower has a maximum between the start of the
    /// step before and this step's end: a search over the two steps' interpolants locates it.
    /// A phase's last step is checked by [`Recorder::finish_phase`] with the one-sided
    /// difference at its end.
    pub(crate) fn step<const N: usize, M: PhaseSystem<N>>(
        &mut self,
        model: &M,
        step: &DenseStep<'_, N>,
        previous: Option<&StoredStep<N>>,
        phase_end: f64,
    ) {
        let ts = step.t_start();
        let te = step.t_end();
        let h = te - ts;
        if h <= 0.0 {
            return;
        }
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut vc = std::mem::take(&mut self.vc);
        // the step's end first: the right-hand side has just been evaluated there (the
        // model's memos serve it)
        let alt_e = model.quantities(te, step.y_end(), &mut loads, &mut vc);
        if !self.slope_known {
            // a phase's first step: the slopes at its start by forward differences
            let delta = SLOPE_STEP * h;
            let mut va = std::mem::take(&mut self.va);
            let ya = step.interpolate(ts + delta);
            model.quantities(ts + delta, &ya, &mut loads, &mut va);
            for ((r, a), p) in self.rising.iter_mut().zip(&va).zip(&self.prev_vals) {
                *r = a > p;
            }
            self.heat_slope = (va[Q_HEAT] - self.prev_vals[Q_HEAT]) / delta;
            self.va = va;
            self.slope_known = true;
        }
        self.tmp_loads = loads;
        self.heat_step(ts, te, vc[Q_HEAT]);
        let body_end = model.body_state(step.y_end());
        self.follow_downrange(model.geo(), te, &position(&body_end));
        self.check_finite(te, &vc);
        if self.bad.is_none() {
            self.last = (te, body_end);
        }
        // The searches first (each changes only its own quantity's maximum), then every
        // quantity's end value as a candidate and its new direction: the same maxima as one
        // pass per quantity, without the bounds checks of indexing four arrays.
        let from_t = previous.map_or(ts, StoredStep::t_start);
        let mut from = 0;
        while let Some(k) = (from..self.nq).find(|&k| self.rising[k] && vc[k] < self.prev_vals[k]) {
            let state_at = |t: f64| match previous {
                Some(p) if t < ts => p.interpolate(t),
                _ => step.interpolate(t),
            };
            // the three samples: the bracket's ends and the highest between them
            let known = previous.map(|_| {
                [
                    Point {
                        t: from_t,
                        value: self.older_vals[k],
                        companion: self.older_altitude,
                    },
                    Point {
                        t: ts,
                        value: self.prev_vals[k],
                        companion: self.prev_altitude,
                    },
                    Point {
                        t: te,
                        value: vc[k],
                        companion: alt_e,
                    },
                ]
            });
            self.search_max(model, state_at, k, from_t, te, known);
            from = k + 1;
        }
        for (((best, rising), &c), &p) in self
            .best
            .iter_mut()
            .zip(&mut self.rising)
            .zip(&vc)
            .zip(&self.prev_vals)
        {
            best.offer(c, te, alt_e);
            *rising = c > p;
        }
        for ((peaks, &j), &c) in self
            .stage_peaks
            .iter_mut()
            .zip(&self.transition_of_stage)
            .zip(&vc[Q_STAGE0..])
        {
            peaks[j].offer(c, te, alt_e);
        }
        // output samples on the grid t0 + i·dt inside (ts, te), and at te unless te ends the
        // phase (the phase's event row follows); none without rows to keep. The index starts
        // at most a rounding or two below the step: a few skips, bounded, and at most
        // MAX_TRAJECTORY_SAMPLES rows in all.
        if self.keep_rows {
            let (t0, dt) = (self.grid_t0, self.grid_dt);
            let (phase, config) = (self.phase, self.config);
            let rows = &mut self.rows;
            let canopy_rows = &mut self.canopy_rows;
            let mut i = ((ts - t0) / dt).floor() as i64 + 1;
            let last_ok = te < phase_end - 1e-9;
            let mut skips = 0;
            while !self.overflow {
                let t = t0 + i as f64 * dt;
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
                if rows.len() >= MAX_TRAJECTORY_SAMPLES {
                    self.overflow = true;
                    break;
                }
                // as `push_row`, with the grid and the labels in locals
                let y = step.interpolate(t.min(te));
                rows.push(raw_row(model, t, &y, phase, config, canopy_rows));
                i = i.saturating_add(1);
            }
        }
        std::mem::swap(&mut self.older_vals, &mut self.prev_vals);
        self.prev_vals.copy_from_slice(&vc);
        self.older_altitude = self.prev_altitude;
        self.prev_altitude = alt_e;
        self.vc = vc;
    }

    /// A phase's end after its `last` step: the one-sided differences at the step's end give
    /// the heat flux's end slope (the last step's heat correction) and each quantity that
    /// rose into the end but was falling there a search on the last step.
    pub(crate) fn finish_phase<const N: usize, M: PhaseSystem<N>>(
        &mut self,
        model: &M,
        last: &StoredStep<N>,
    ) {
        let (ts, te) = (last.t_start(), last.t_end());
        let Some(pending) = self.heat_pending.take() else {
            return;
        };
        if te - ts <= 0.0 {
            return;
        }
        let delta = SLOPE_STEP * (te - ts);
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut vb = std::mem::take(&mut self.vb);
        let yb = last.interpolate(te - delta);
        model.quantities(te - delta, &yb, &mut loads, &mut vb);
        self.tmp_loads = loads;
        let slope_end = (self.prev_vals[Q_HEAT] - vb[Q_HEAT]) / delta;
        self.heat_load += heat_correction(pending.t1 - pending.t0, pending.s0, slope_end);
        let mut from = 0;
        while let Some(k) = (from..self.nq).find(|&k| self.rising[k] && self.prev_vals[k] < vb[k]) {
            self.search_max(model, |t| last.interpolate(t), k, ts, te, None);
            from = k + 1;
        }
        self.vb = vb;
    }
}

/// The one-sided difference step of the slopes at a phase's ends, relative to the step.
const SLOPE_STEP: f64 = 1e-6;

/// A step's heat load waiting for the heat flux's slope at its end: from (t0, q0) with slope
/// s0 to (t1, q1), the phase's sample before it (if any) in `before`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct HeatPending {
    before: Option<(f64, f64)>,
    t0: f64,
    q0: f64,
    s0: f64,
    t1: f64,
    q1: f64,
}

/// The end correction h²/12·(f0' − f1') of the trapezoidal rule over a step of size `h` with
/// end slopes `s0`, `s1` (Euler–Maclaurin: the integral of the cubic Hermite interpolant).
#[inline]
fn heat_correction(h: f64, s0: f64, s1: f64) -> f64 {
    h * h / 12.0 * (s0 - s1)
}

/// The slope at `t[j]` of the polynomial through the samples (t, q) (Lagrange's form:
/// L_j'(t_j) = Σ_{m≠j} 1/(t_j − t_m), L_i'(t_j) = Π_{m≠i,j} (t_j − t_m) / Π_{m≠i} (t_i − t_m)),
/// of order n − 1 for n samples.
#[inline]
fn lagrange_slope<const K: usize>(t: [f64; K], q: [f64; K], j: usize) -> f64 {
    let mut slope = 0.0;
    for i in 0..K {
        let weight = if i == j {
            (0..K)
                .filter(|&m| m != j)
                .map(|m| 1.0 / (t[j] - t[m]))
                .sum()
        } else {
            let num: f64 = (0..K)
                .filter(|&m| m != i && m != j)
                .map(|m| t[j] - t[m])
                .product();
            let den: f64 = (0..K).filter(|&m| m != i).map(|m| t[i] - t[m]).product();
            num / den
        };
        slope += weight * q[i];
    }
    slope
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slopes of polynomials up to the stencil's order are exact (to rounding) on uneven
    /// samples: a quadratic from three samples, a cubic from four, at every node.
    #[test]
    fn lagrange_slopes_are_exact_for_polynomials_of_their_order() {
        let t = [0.3, 0.7, 1.6, 2.0];
        let cubic = |x: f64| 2.0 - 3.0 * x + 0.5 * x * x - 1.25 * x * x * x;
        let cubic_slope = |x: f64| -3.0 + x - 3.75 * x * x;
        for j in 0..4 {
            let s = lagrange_slope(t, t.map(cubic), j);
            assert!((s - cubic_slope(t[j])).abs() < 1e-12, "{j}: {s}");
        }
        let quad = |x: f64| 1.0 + 4.0 * x - 2.5 * x * x;
        let t3 = [0.3, 0.7, 1.6];
        for j in 0..3 {
            let s = lagrange_slope(t3, t3.map(quad), j);
            assert!((s - (4.0 - 5.0 * t3[j])).abs() < 1e-12, "{j}: {s}");
        }
    }

    /// The corrected trapezoidal rule with exact end slopes integrates a cubic exactly.
    #[test]
    fn the_corrected_trapezoid_integrates_a_cubic() {
        let (a, b) = (0.4_f64, 1.9_f64);
        let f = |x: f64| x * x * x - 2.0 * x;
        let df = |x: f64| 3.0 * x * x - 2.0;
        let integral = |x: f64| x.powi(4) / 4.0 - x * x;
        let rule = 0.5 * (b - a) * (f(a) + f(b)) + heat_correction(b - a, df(a), df(b));
        assert!((rule - (integral(b) - integral(a))).abs() < 1e-13, "{rule}");
    }
}
