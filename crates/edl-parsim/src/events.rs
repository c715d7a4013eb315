//! The event functions of a phase: the ground (altitude through `ground_altitude_m`), the
//! armed stage's state conditions (altitude, Mach, dynamic pressure falling through a value)
//! and the pending altitude disreefs ([`crate::reefing`]), located by edl-ode on the dense
//! output, and the armed stage's barometric sensors, sampled on every accepted step
//! ([`crate::sensor`]).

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

/// Ground contact (event 0), the armed stage's conditions (events 1 ..= `conds.len()`), then
/// the pending altitude disreefs.
pub(crate) struct Events<'m, 'a> {
    pub(crate) model: &'m Model<'a>,
    pub(crate) ground: f64,
    pub(crate) conds: &'m [Cond],
    /// (stage, altitude \[m\]) of the pending `AltitudeBelow` disreefs.
    pub(crate) disreef_altitudes: &'m [(usize, f64)],
    /// The armed stage's barometric sensors, sampled on every accepted step.
    pub(crate) sensors: &'m RefCell<Vec<SensorRun>>,
}

impl EventSet<6> for Events<'_, '_> {
    fn len(&self) -> usize {
        1 + self.conds.len() + self.disreef_altitudes.len()
    }
    fn value(&self, index: usize, t: f64, y: &State) -> f64 {
        if index == 0 {
            return self.model.altitude(y) - self.ground;
        }
        let Some(cond) = self.conds.get(index - 1) else {
            let (_, altitude) = self.disreef_altitudes[index - 1 - self.conds.len()];
            return self.model.altitude(y) - altitude;
        };
        match *cond {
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
