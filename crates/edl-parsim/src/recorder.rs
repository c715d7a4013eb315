//! The recorder of a run: output rows on the `output_step_s` grid, the maxima found on every
//! accepted step's dense output, and the heat load.
//!
//! Maxima: every step's end value is a candidate; where the one-sided finite-difference slopes
//! at the two ends of a step change sign from + to −, a search on the step's interpolant
//! ([`crate::max_search`], Brent's method) locates the interior maximum (to 1e-7 of the step). Heat load: the end-corrected trapezoidal rule
//! h/2·(q̇₀ + q̇₁) + h²/12·(q̇₀' − q̇₁') per step. The recorder never stores more than
//! [`MAX_TRAJECTORY_SAMPLES`] rows; the first non-finite quantity is remembered for the error.
//!
//! Downrange: the unwrapped angle needs a reference within half a turn. It is computed at every
//! phase start and at the step ends where the planet-fixed position may have moved by a tenth
//! of its distance ρ from the centre in the great circle's plane since the last computation
//! (|Δr| + ω·|Δt|·|r| > ρ/10, so less than 0.101 rad in between:
//! [`edl_core::planet::Downrange::angle_and_radius`]), and at the last step end whenever the
//! run reads it ([`Recorder::theta_reference`]): the same unwrapped angles as a computation at
//! every step end, for one atan2 per tenth of ρ travelled instead of one per step.

use edl_ode::DenseStep;

use crate::max_search::brent_max;

use nalgebra::{SVector, Vector3};

use crate::geometry::Geometry;
use crate::model::{
    NO_CANOPY, Q_BODY, Q_DECEL, Q_DYNP, Q_HEAT, Q_MACH, Q_SPEED, Q_STAGE0, Q_TOTAL, RawRow,
    State, position,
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
    pub(crate) prev_vals: Vec<f64>,
    pub(crate) heat_at: Option<(f64, f64)>,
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
    /// d(heat flux)/dt at the end of the last step (at the start of the next).
    pub(crate) heat_slope: Option<f64>,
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
            heat_at: None,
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
    fn push_row<const N: usize, M: PhaseSystem<N>>(&mut self, model: &M, t: f64, y: &SVector<f64, N>) {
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
        self.heat_at = Some((t, vals[Q_HEAT]));
        self.theta_reference(model.geo());
        self.set_theta(model.geo(), t, &position(&body));
        self.push_row(model, t, y);
        self.tmp_loads = loads;
        self.prev_vals = vals;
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

    /// The maximum of quantity `k` on [a, b] of the step's interpolant ([`brent_max`]).
    fn search_max<const N: usize, M: PhaseSystem<N>>(
        &mut self,
        model: &M,
        step: &DenseStep<'_, N>,
        k: usize,
        a: f64,
        b: f64,
    ) {
        let mut loads = std::mem::take(&mut self.tmp_loads);
        let mut vals = std::mem::take(&mut self.vg);
        let f = |t: f64| -> (f64, f64) {
            let y = step.interpolate(t);
            let h = model.quantities(t, &y, &mut loads, &mut vals);
            (vals[k], h)
        };
        let (t, v, h) = brent_max(f, a, b);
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

    /// One accepted step: maxima (endpoint values, and a search for the maximum where the
    /// one-sided finite-difference slopes at the two ends change sign from + to −), output
    /// samples, heat load. The slope at a step's start is the previous step's end slope (the
    /// solution is smooth inside a phase); only a phase's first step differences forward.
    pub(crate) fn step<const N: usize, M: PhaseSystem<N>>(
        &mut self,
        model: &M,
        step: &DenseStep<'_, N>,
        phase_end: f64,
    ) {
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
        // the step's end first: the right-hand side has just been evaluated there (the
        // model's memos serve it)
        let alt_e = model.quantities(te, step.y_end(), &mut loads, &mut vc);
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
        self.tmp_loads = loads;
        // heat load: the corrected trapezoidal rule (Euler–Maclaurin with the end slopes,
        // fourth order like Simpson's): h/2·(f0 + f1) + h²/12·(f0' − f1')
        let q_start = self.heat_at.map_or(self.prev_vals[Q_HEAT], |(_, q)| q);
        let slope_e = (vc[Q_HEAT] - vb[Q_HEAT]) / delta;
        let slope_s = self.heat_slope.unwrap_or(slope_e);
        self.heat_load += 0.5 * h * (q_start + vc[Q_HEAT]) + h * h / 12.0 * (slope_s - slope_e);
        self.heat_slope = Some(slope_e);
        self.heat_at = Some((te, vc[Q_HEAT]));
        let body_end = model.body_state(step.y_end());
        self.follow_downrange(model.geo(), te, &position(&body_end));
        self.check_finite(te, &vc);
        if self.bad.is_none() {
            self.last = (te, body_end);
        }
        // The searches first (each changes only its own quantity's maximum), then every
        // quantity's end value as a candidate and its new slope sign: the same maxima as one
        // pass per quantity, without the bounds checks of indexing four arrays.
        let mut from = 0;
        while let Some(k) = (from..self.nq).find(|&k| self.rising[k] && vc[k] < vb[k]) {
            self.search_max(model, step, k, ts, te);
            from = k + 1;
        }
        for (((best, rising), &c), &b) in
            self.best.iter_mut().zip(&mut self.rising).zip(&vc).zip(&vb)
        {
            best.offer(c, te, alt_e);
            *rising = c > b;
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
        self.prev_vals.copy_from_slice(&vc);
        self.va = va;
        self.vb = vb;
        self.vc = vc;
    }
}
