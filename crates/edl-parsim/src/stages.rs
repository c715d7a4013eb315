//! The stage state machine of a run: arming (stage 0 at release, stage k when stage k − 1
//! fires), triggers (now, a timer, or an event condition for [`crate::events`]), the delay to
//! line stretch, the opening and the disreefs (each a transition of [`crate::opening`] in the
//! sequence of [`crate::reefing`]), the end of a transition and of an over-inflation, the
//! release of the previous stage, a pack's ejection and the return to the rigid model of a
//! stage on elastic lines ([`crate::deployment`]), and the event log with the full state at
//! each of them.

use std::cell::RefCell;

use crate::case::{BaroSensor, ParSimCase, Trigger};
use crate::error::{SimError, StateReached};
use crate::events::Cond;
use crate::geometry::Geometry;
use crate::deployment::Riser;
use crate::elastic::{ElasticModel, join, joined_velocity};
use crate::model::{Air, CanopyAero, Diag, ElasticPhase, Model, PhaseConfig, State, position};
use crate::opening::AreaLaw;
use crate::output::{Event, StateAt};
use crate::reefing::{Disreef, Progress, target_level, transition_model};
use crate::sensor::{Detect, SensorRun};

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Timer {
    Trigger(usize),
    /// The deployment after the trigger's delay: line stretch, or a pack's ejection.
    LineStretch(usize),
    /// A stage on elastic lines returns to the rigid model.
    Rigid(usize),
    /// The end of the stage's transition in progress (its inflation or fill time).
    TransitionEnd(usize),
    DecayEnd(usize),
    /// A reefing step's `TimeAfterLineStretch` disreef.
    Disreef(usize),
}

/// The start of one of a stage's transitions (the opening, a disreef), for its peak load.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TransitionStart {
    pub(crate) time_s: f64,
    pub(crate) altitude_m: f64,
    /// The inflation or fill time used \[s\].
    pub(crate) inflation_time_s: f64,
    /// The stage's reported load at the start, under the transition's law \[N\]: the peak of
    /// a transition that another replaces at the same instant.
    pub(crate) load_n: f64,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct StageRt {
    pub(crate) trigger: Option<StateAt>,
    /// The filtered reading of the barometric sensor that fired the trigger.
    pub(crate) sensor_reading: Option<f64>,
    pub(crate) line_stretch: Option<StateAt>,
    pub(crate) full_open: Option<StateAt>,
    pub(crate) released: Option<f64>,
    pub(crate) inflation_time: Option<f64>,
    pub(crate) steady_at_open: Option<f64>,
    /// Where the canopy is in its opening sequence.
    pub(crate) progress: Progress,
    /// The transitions started: the opening, then one per disreef.
    pub(crate) transitions: Vec<TransitionStart>,
    /// The fraction of CdS0 the transition in progress reaches at the end of its inflation
    /// (above its target after an over-inflation).
    pub(crate) peak_level: f64,
    /// When a stage on elastic lines returned to the rigid model.
    pub(crate) rigid: Option<f64>,
}

impl StageRt {
    /// Disreefs so far: the index of the stage's transition in progress or last made.
    pub(crate) fn disreefs(&self) -> usize {
        self.transitions.len().saturating_sub(1)
    }
}

/// Pending outcome of arming a trigger.
pub(crate) enum Armed {
    Now,
    Later { times: Vec<f64>, conds: Vec<Cond> },
}

pub(crate) struct Sim<'c> {
    pub(crate) case: &'c ParSimCase,
    pub(crate) geo: Geometry,
    pub(crate) air: Air,
    pub(crate) canopies: Vec<CanopyAero<'c>>,
    pub(crate) mass: f64,
    pub(crate) t0: f64,
    pub(crate) t: f64,
    pub(crate) y: State,
    pub(crate) cfg: PhaseConfig,
    pub(crate) configs: Vec<PhaseConfig>,
    pub(crate) rt: Vec<StageRt>,
    pub(crate) timers: Vec<(f64, Timer)>,
    pub(crate) conds: Vec<Cond>,
    /// The armed stage's barometric sensors (its conditions `Cond::Sensor(i)`).
    pub(crate) sensors: RefCell<Vec<SensorRun>>,
    pub(crate) events: Vec<Event>,
    pub(crate) phases: Vec<String>,
    pub(crate) theta_ref: f64,
    /// Stages (k ≥ 1) whose altitude trigger was already true when they were armed.
    pub(crate) armed_now: Vec<usize>,
    /// The pending `AltitudeBelow` disreefs: (stage, altitude \[m\]), events after `conds`.
    pub(crate) disreef_altitudes: Vec<(usize, f64)>,
    /// The canopy's ECI state while a stage is on elastic lines (`cfg.elastic`).
    pub(crate) canopy: Option<State>,
}

/// The equations of motion of the current phase.
pub(crate) enum PhaseModel<'s> {
    Rigid(Model<'s>),
    Elastic(ElasticModel<'s>),
}

impl<'c> Sim<'c> {
    pub(crate) fn model(&self) -> Model<'_> {
        Model::new(
            &self.case.body,
            &self.geo,
            &self.air,
            &self.canopies,
            self.mass,
            &self.cfg,
        )
    }

    /// The state reached for an error message: `(t, y)`, the last accepted state.
    pub(crate) fn reached_at(&self, (t, y): (f64, State)) -> StateReached {
        let m = self.model();
        let mut loads = vec![0.0; self.canopies.len()];
        let d = m.diag(t, &y, self.theta_ref, &mut loads);
        StateReached {
            time_s: t,
            altitude_m: d.altitude,
            range_m: self.geo.range(d.theta),
            speed_m_s: d.speed,
        }
    }

    /// The current phase's equations of motion.
    pub(crate) fn phase_model(&self) -> PhaseModel<'_> {
        match (self.cfg.elastic, self.canopy) {
            (Some(e), Some(_)) => PhaseModel::Elastic(ElasticModel::new(
                self.case,
                &self.geo,
                &self.air,
                &self.canopies,
                self.mass,
                &self.cfg,
                e,
            )),
            _ => PhaseModel::Rigid(self.model()),
        }
    }

    pub(crate) fn diag_now(&self) -> (Diag, Vec<f64>) {
        let mut loads = vec![0.0; self.canopies.len()];
        let d = match self.phase_model() {
            PhaseModel::Elastic(m) => {
                let canopy = self.canopy.unwrap_or(self.y);
                m.diag(self.t, &join(&self.y, &canopy), self.theta_ref, &mut loads)
            }
            PhaseModel::Rigid(m) => m.diag(self.t, &self.y, self.theta_ref, &mut loads),
        };
        (d, loads)
    }

    pub(crate) fn state_at(&self) -> StateAt {
        let (d, _) = self.diag_now();
        StateAt {
            time_s: d.t,
            altitude_m: d.altitude,
            range_m: self.geo.range(d.theta),
            speed_m_s: d.speed,
            flight_path_angle_deg: d.fpa_deg,
            mach: d.mach,
            dynamic_pressure_pa: d.q,
            latitude_deg: d.place.latitude_deg,
            longitude_deg: d.place.longitude_deg,
            north_m: d.place.north,
            east_m: d.place.east,
        }
    }

    pub(crate) fn event(&mut self, kind: &str, stage: Option<usize>) {
        let (d, _) = self.diag_now();
        self.events.push(Event {
            kind: kind.to_string(),
            stage: stage.map_or(String::new(), |k| self.case.stages[k].name.clone()),
            time_s: d.t,
            altitude_m: d.altitude,
            range_m: self.geo.range(d.theta),
            speed_m_s: d.speed,
            horizontal_speed_m_s: d.v_h,
            vertical_speed_m_s: d.v_v,
            flight_path_angle_deg: d.fpa_deg,
            mach: d.mach,
            dynamic_pressure_pa: d.q,
            density_kg_m3: d.rho,
            airspeed_m_s: d.airspeed,
            latitude_deg: d.place.latitude_deg,
            longitude_deg: d.place.longitude_deg,
            north_m: d.place.north,
            east_m: d.place.east,
            state: [
                self.y[0], self.y[1], self.y[2], self.y[3], self.y[4], self.y[5],
            ],
        });
    }

    pub(crate) fn label(&mut self) -> u32 {
        let mut name = "free_fall".to_string();
        for (k, rt) in self.rt.iter().enumerate().rev() {
            if rt.trigger.is_some() {
                name = format!("{}_{}", self.case.stages[k].name, rt.progress.label());
                break;
            }
        }
        self.label_index(name)
    }

    pub(crate) fn label_index(&mut self, name: String) -> u32 {
        if let Some(i) = self.phases.iter().position(|p| *p == name) {
            i as u32
        } else {
            self.phases.push(name);
            (self.phases.len() - 1) as u32
        }
    }

    /// A trigger firing at time `at`: now if that has passed.
    pub(crate) fn arm_at(&self, at: f64) -> Armed {
        if at <= self.t {
            Armed::Now
        } else {
            Armed::Later {
                times: vec![at],
                conds: vec![],
            }
        }
    }

    pub(crate) fn arm_trigger(&self, trig: &Trigger, prev_time: f64) -> Armed {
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
            Trigger::BarometricBelow { altitude_m, sensor } => {
                self.arm_sensor(sensor, Detect::Below(*altitude_m))
            }
            Trigger::AfterApogee { delay_s, sensor } => {
                self.arm_sensor(sensor, Detect::Apogee { delay_s: *delay_s })
            }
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

    /// A sensor armed now: its first sample is the current state; it fires now if that
    /// sample satisfies its logic, else at an event.
    fn arm_sensor(&self, sensor: &BaroSensor, detect: Detect) -> Armed {
        let mut run = SensorRun::new(sensor, detect, self.t);
        let altitude = self.model().altitude(&self.y);
        run.advance(self.t, |_| altitude);
        let now = run.fire_at().is_some_and(|t| t <= self.t);
        let mut sensors = self.sensors.borrow_mut();
        sensors.push(run);
        if now {
            return Armed::Now;
        }
        Armed::Later {
            times: vec![],
            conds: vec![Cond::Sensor(sensors.len() - 1)],
        }
    }

    pub(crate) fn arm(&mut self, k: usize) -> Result<(), SimError> {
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

    pub(crate) fn fire(&mut self, k: usize) -> Result<(), SimError> {
        self.rt[k].trigger = Some(self.state_at());
        // the sensor that fired: the one whose firing time is now
        let t = self.t;
        self.rt[k].sensor_reading = self
            .sensors
            .get_mut()
            .iter()
            .filter(|s| s.fire_at().is_some_and(|at| (at - t).abs() <= 1e-9))
            .map(SensorRun::filtered_m)
            .next();
        self.event("trigger", Some(k));
        self.conds.clear();
        self.sensors.get_mut().clear();
        self.timers.retain(|(_, x)| *x != Timer::Trigger(k));
        let delay = self.case.stages[k].delay_s;
        if delay == 0.0 {
            self.deploy(k)?;
        } else {
            self.timers.push((self.t + delay, Timer::LineStretch(k)));
        }
        if k + 1 < self.case.stages.len() {
            self.arm(k + 1)?;
        }
        Ok(())
    }

    /// Stage `k`'s deployment after its trigger's delay: line stretch at once, or on elastic
    /// lines the pack's ejection (line stretch follows as an event) or the lines laid out taut
    /// behind the body ([`crate::deployment`]). A stage still on elastic lines becomes rigid
    /// first: one stage at a time is a mass of its own.
    pub(crate) fn deploy(&mut self, k: usize) -> Result<(), SimError> {
        let Some(deployment) = &self.case.stages[k].deployment else {
            return self.line_stretch(k);
        };
        if let Some(e) = self.cfg.elastic {
            self.make_rigid(e.stage);
        }
        let length = self.case.stages[k].line_length_m.unwrap_or(1.0);
        let riser = Riser::of(deployment, length, self.mass);
        let (_, _, v_air) = self.model().velocities(&self.y);
        let speed = v_air.norm();
        // backwards along the air-relative velocity; straight up in still air at rest
        let back = if speed > 0.0 {
            -v_air / speed
        } else {
            self.geo.planet.local(&position(&self.y)).up
        };
        let (m_b, m_c) = (riser.body_mass_kg, riser.canopy_mass_kg);
        let mut canopy = self.y;
        match &deployment.ejection {
            Some(e) => {
                let s = e.speed_m_s;
                for i in 0..3 {
                    self.y[3 + i] -= m_c / (m_b + m_c) * s * back[i];
                    canopy[3 + i] = self.y[3 + i] + s * back[i];
                }
                self.canopy = Some(canopy);
                self.cfg.elastic = Some(ElasticPhase {
                    stage: k,
                    stretched: false,
                });
                self.event("ejection", Some(k));
                Ok(())
            }
            None => {
                for i in 0..3 {
                    canopy[i] += length * back[i];
                }
                self.canopy = Some(canopy);
                self.cfg.elastic = Some(ElasticPhase {
                    stage: k,
                    stretched: true,
                });
                self.line_stretch(k)
            }
        }
    }

    /// The stage on elastic lines joins the body: one mass at the body's position with the
    /// centre of mass's velocity (momentum conserved); the `lines_rigid` event.
    pub(crate) fn make_rigid(&mut self, k: usize) {
        self.timers.retain(|(_, x)| *x != Timer::Rigid(k));
        let (Some(e), Some(canopy)) = (self.cfg.elastic, self.canopy) else {
            return;
        };
        if e.stage != k {
            return;
        }
        let Some(deployment) = &self.case.stages[k].deployment else {
            return;
        };
        let riser = Riser::of(
            deployment,
            self.case.stages[k].line_length_m.unwrap_or(1.0),
            self.mass,
        );
        let v = joined_velocity(&riser, &self.y, &canopy);
        self.y = State::new(self.y[0], self.y[1], self.y[2], v.x, v.y, v.z);
        self.cfg.elastic = None;
        self.canopy = None;
        self.rt[k].rigid = Some(self.t);
        self.event("lines_rigid", Some(k));
    }

    /// After stage `k`'s last transition: its return to the rigid model, if it is on
    /// elastic lines.
    fn schedule_rigid(&mut self, k: usize) {
        if self.cfg.elastic.is_some_and(|e| e.stage == k) {
            if let Some(d) = &self.case.stages[k].deployment {
                self.timers.push((self.t + d.rigid_after_s, Timer::Rigid(k)));
            }
        }
    }

    pub(crate) fn line_stretch(&mut self, k: usize) -> Result<(), SimError> {
        if let Some(e) = self.cfg.elastic.as_mut().filter(|e| e.stage == k) {
            e.stretched = true;
        }
        let stage = &self.case.stages[k];
        self.rt[k].line_stretch = Some(self.state_at());
        self.event("line_stretch", Some(k));
        if stage.release_previous && k > 0 {
            let p = k - 1;
            self.cfg.laws[p] = AreaLaw::Off;
            self.cfg.shocks[p] = None;
            self.timers.retain(|(_, x)| {
                !matches!(x, Timer::LineStretch(j) | Timer::TransitionEnd(j) | Timer::DecayEnd(j) | Timer::Disreef(j) if *j == p)
            });
            self.disreef_altitudes.retain(|(j, _)| *j != p);
            self.rt[p].released = Some(self.t);
            self.rt[p].progress = Progress::Released;
            self.event("released", Some(p));
        }
        if let Some(a) = stage.body_alpha_after_deg {
            self.cfg.body_alpha = a;
        }
        if !self.case.body.drag_under_canopy {
            self.cfg.body_on = false;
        }
        self.begin_transition(k)
    }

    /// Starts stage `k`'s next transition (the opening at line stretch, else the one of its
    /// latest disreef) from the drag-area fraction it has now ([`crate::reefing`]), and arms
    /// the disreef of the reefed area it leads to.
    fn begin_transition(&mut self, k: usize) -> Result<(), SimError> {
        let stage = &self.case.stages[k];
        let j = self.rt[k].transitions.len();
        let from = self.cfg.laws[k].factor(self.t);
        let to = target_level(stage, j);
        let airspeed = if transition_model(stage, j).fill_constant().is_some() {
            self.diag_now().0.airspeed
        } else {
            0.0
        };
        let transition =
            transition_model(stage, j).transition(stage, self.t, from, to, airspeed)?;
        self.cfg.laws[k] = transition.law;
        self.cfg.shocks[k] = transition.shock;
        // a transition in progress ends here
        self.timers
            .retain(|(_, x)| !matches!(x, Timer::TransitionEnd(i) | Timer::DecayEnd(i) if *i == k));
        let (d, loads) = self.diag_now();
        let rt = &mut self.rt[k];
        rt.transitions.push(TransitionStart {
            time_s: self.t,
            altitude_m: d.altitude,
            inflation_time_s: transition.duration_s,
            load_n: loads[k],
        });
        rt.peak_level = transition.peak_level;
        rt.progress = if j == 0 {
            Progress::Inflating
        } else {
            Progress::Disreefing
        };
        if j == 0 {
            rt.inflation_time = Some(transition.duration_s);
        }
        if transition.duration_s > 0.0 {
            self.timers
                .push((self.t + transition.duration_s, Timer::TransitionEnd(k)));
        } else {
            self.transition_end(k);
        }
        if j < stage.reefing.len() {
            self.arm_disreef(k, j)?;
        }
        Ok(())
    }

    /// Arms step `j`'s disreef of stage `k`: at once if it is already met.
    fn arm_disreef(&mut self, k: usize, j: usize) -> Result<(), SimError> {
        match self.case.stages[k].reefing[j].disreef {
            Disreef::TimeAfterLineStretch { time_s } => {
                let line_stretch = self.rt[k].line_stretch.map_or(self.t, |s| s.time_s);
                match self.arm_at(line_stretch + time_s) {
                    Armed::Now => self.disreef(k),
                    Armed::Later { .. } => {
                        self.timers.push((line_stretch + time_s, Timer::Disreef(k)));
                        Ok(())
                    }
                }
            }
            Disreef::AltitudeBelow { altitude_m } => {
                if self.model().altitude(&self.y) <= altitude_m {
                    self.disreef(k)
                } else {
                    self.disreef_altitudes.push((k, altitude_m));
                    Ok(())
                }
            }
        }
    }

    /// Fires the pending altitude disreefs the current state already meets: one whose
    /// crossing coincided with another event, located first, would otherwise start the next
    /// phase already below its altitude and never cross it.
    pub(crate) fn disreefs_met(&mut self) -> Result<(), SimError> {
        let altitude = self.model().altitude(&self.y);
        while let Some(&(k, _)) = self.disreef_altitudes.iter().find(|(_, a)| altitude <= *a) {
            self.disreef(k)?;
        }
        Ok(())
    }

    /// Stage `k`'s reefing line is cut: the transition to its next drag area starts.
    pub(crate) fn disreef(&mut self, k: usize) -> Result<(), SimError> {
        self.disreef_altitudes.retain(|(j, _)| *j != k);
        self.timers.retain(|(_, x)| *x != Timer::Disreef(k));
        self.event("disreef", Some(k));
        self.begin_transition(k)
    }

    /// The end of stage `k`'s transition in progress: `full_open` at the full drag area,
    /// `reefed_open` at a reefed one; an over-inflation's decay follows, or the area is held.
    pub(crate) fn transition_end(&mut self, k: usize) {
        let stage = &self.case.stages[k];
        let j = self.rt[k].disreefs();
        let to = target_level(stage, j);
        let full = j == stage.reefing.len();
        if full {
            let st = self.state_at();
            self.rt[k].full_open = Some(st);
            self.rt[k].steady_at_open =
                Some(st.dynamic_pressure_pa * self.canopies[k].cds(st.mach));
            self.event("full_open", Some(k));
        } else {
            self.event("reefed_open", Some(k));
        }
        let after = transition_model(stage, j).after(self.t, self.rt[k].peak_level, to);
        self.cfg.laws[k] = after.law;
        self.rt[k].progress = match after.decay_s {
            Some(decay) => {
                self.timers.push((self.t + decay, Timer::DecayEnd(k)));
                Progress::Overinflated
            }
            None => Self::held(full),
        };
        if full && after.decay_s.is_none() {
            self.schedule_rigid(k);
        }
    }

    /// The progress of a canopy holding its area: open or reefed.
    fn held(full: bool) -> Progress {
        if full {
            Progress::Open
        } else {
            Progress::Reefed
        }
    }

    /// Runs every timer due at the current time (in time order, then insertion order).
    pub(crate) fn process_timers(&mut self) -> Result<(), SimError> {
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
                Timer::LineStretch(k) => self.deploy(k)?,
                Timer::Rigid(k) => self.make_rigid(k),
                Timer::TransitionEnd(k) => self.transition_end(k),
                Timer::DecayEnd(k) => {
                    let stage = &self.case.stages[k];
                    let j = self.rt[k].disreefs();
                    self.cfg.laws[k] = AreaLaw::Steady(target_level(stage, j));
                    let full = j == stage.reefing.len();
                    self.rt[k].progress = Self::held(full);
                    self.event("overinflation_end", Some(k));
                    if full {
                        self.schedule_rigid(k);
                    }
                }
                Timer::Disreef(k) => self.disreef(k)?,
            }
        }
    }
}
