//! The event functions of a phase: the ground (altitude through `ground_altitude_m`) and the
//! armed stage's state conditions (altitude, Mach, dynamic pressure falling through a value),
//! located by edl-ode on the dense output, and its barometric sensors, sampled on every
//! accepted step ([`crate::sensor`]).

use std::cell::RefCell;

use edl_ode::{DenseStep, Direction, EventAction, EventSet};

use crate::model::{Model, State};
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

/// Ground contact and the armed stage's conditions.
pub(crate) struct Events<'m, 'a> {
    pub(crate) model: &'m Model<'a>,
    pub(crate) ground: f64,
    pub(crate) conds: &'m [Cond],
    /// The armed stage's barometric sensors, sampled on every accepted step.
    pub(crate) sensors: &'m RefCell<Vec<SensorRun>>,
}

impl EventSet<6> for Events<'_, '_> {
    fn len(&self) -> usize {
        1 + self.conds.len()
    }
    fn value(&self, index: usize, t: f64, y: &State) -> f64 {
        if index == 0 {
            return self.model.altitude(y) - self.ground;
        }
        match self.conds[index - 1] {
            Cond::Altitude(a) => self.model.altitude(y) - a,
            Cond::Mach(m) => self.model.mach_q(y).0 - m,
            Cond::DynamicPressure(q) => self.model.mach_q(y).1 - q,
            Cond::Sensor(i) => self.sensors.borrow()[i].event_value(t),
        }
    }
    fn observe_step(&self, step: &DenseStep<'_, 6>) {
        for sensor in self.sensors.borrow_mut().iter_mut() {
            sensor.advance(step.t_end(), |t| self.model.altitude(&step.interpolate(t)));
        }
    }
    fn direction(&self, _index: usize) -> Direction {
        Direction::Falling
    }
    fn action(&self, _index: usize) -> EventAction {
        EventAction::Stop
    }
}
