//! The event functions of a phase: the ground (altitude through `ground_altitude_m`), the
//! armed stage's state conditions (altitude, Mach, dynamic pressure falling through a value),
//! the pending altitude disreefs ([`crate::reefing`]) and, while a pack's lines pay out, the
//! line stretch (the separation rising through the line length, [`crate::deployment`]),
//! located by edl-ode on the dense output, and the armed stage's barometric sensors, sampled
//! on every accepted step ([`crate::sensor`]). Every condition is the body's.

use std::cell::RefCell;

use edl_ode::{DenseStep, Direction, EventAction, EventSet};
use nalgebra::SVector;

use crate::phase_system::PhaseSystem;
use crate::sensor::SensorRun;

/// A state-dependent trigger condition of the armed stage.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Cond {
    Altitude(f64),
    Mach(f64),
    DynamicPressure(f64),
    /// The sensor of that index in [`Events::sensors`] ([`crate::sensor`]).
    Sensor(usize),
}

/// Ground contact (event 0), the armed stage's conditions (events 1 ..= `conds.len()`), the
/// pending altitude disreefs, then the line stretch when the system awaits one.
pub(crate) struct Events<'m, M> {
    pub(crate) model: &'m M,
    pub(crate) ground: f64,
    pub(crate) conds: &'m [Cond],
    /// (stage, altitude \[m\]) of the pending `AltitudeBelow` disreefs.
    pub(crate) disreef_altitudes: &'m [(usize, f64)],
    /// The armed stage's barometric sensors, sampled on every accepted step.
    pub(crate) sensors: &'m RefCell<Vec<SensorRun>>,
}

/// The index of the line-stretch event (when the system awaits one) after the ground, `conds`
/// conditions and `disreefs` pending altitude disreefs.
pub(crate) fn line_stretch_index(conds: usize, disreefs: usize) -> usize {
    1 + conds + disreefs
}

impl<M> Events<'_, M> {
    /// The index of this set's line-stretch event.
    fn line_stretch_index(&self) -> usize {
        line_stretch_index(self.conds.len(), self.disreef_altitudes.len())
    }
}

impl<const N: usize, M: PhaseSystem<N>> EventSet<N> for Events<'_, M> {
    fn len(&self) -> usize {
        self.line_stretch_index() + usize::from(self.model.awaits_line_stretch())
    }
    fn value(&self, index: usize, t: f64, y: &SVector<f64, N>) -> f64 {
        if index == 0 {
            return self.model.altitude(y) - self.ground;
        }
        let Some(cond) = self.conds.get(index - 1) else {
            let Some(&(_, altitude)) = self.disreef_altitudes.get(index - 1 - self.conds.len())
            else {
                return self.model.line_gap(y);
            };
            return self.model.altitude(y) - altitude;
        };
        match *cond {
            Cond::Altitude(a) => self.model.altitude(y) - a,
            Cond::Mach(m) => self.model.mach_q(y).0 - m,
            Cond::DynamicPressure(q) => self.model.mach_q(y).1 - q,
            Cond::Sensor(i) => self.sensors.borrow()[i].event_value(t),
        }
    }
    fn observe_step(&self, step: &DenseStep<'_, N>) {
        for sensor in self.sensors.borrow_mut().iter_mut() {
            sensor.advance(step.t_end(), |t| self.model.altitude(&step.interpolate(t)));
        }
    }
    fn direction(&self, index: usize) -> Direction {
        if index == self.line_stretch_index() {
            Direction::Rising
        } else {
            Direction::Falling
        }
    }
    fn action(&self, _index: usize) -> EventAction {
        EventAction::Stop
    }
}
