//! The event functions of a run (edl-ode, located to 1e-10 s on the dense output), in this
//! order, each only when the case asks for it:
//!
//! | event | function g(t, y) | fires | action |
//! |---|---|---|---|
//! | ground impact | h − `stop.ground_altitude_m` | falling | stop |
//! | stop altitude | h − `stop.stop_altitude_m` | falling | stop |
//! | stop Mach | M − `stop.stop_mach_below` | falling (a downward crossing after the start) | stop |
//! | stop dynamic pressure | q − `stop.stop_dynamic_pressure_below_Pa` | falling | stop |
//! | stop attitude | the held-time function of [`edl_ode::HeldCondition`] on c = max(θ_bay − θ_max, h − h_armed) | rising: c ≤ 0 has held for `hold_s` | stop |
//! | report altitude k | h − `output.report_altitudes_m[k]` | falling | record |
//!
//! h is the altitude, M the Mach number, q the dynamic pressure and θ_bay the bay–flow angle of
//! the state, as the trajectory columns give them ([`crate::output`]); `h_armed` is
//! `stop.stop_attitude.armed_below_altitude_m` (+∞ when not given).

use edl_ode::{Direction, EventAction, EventSet, HeldCondition, StopReason};

use crate::case::{AttitudeHold, TumSimCase};
use crate::model::{Model, N, State};
use crate::output::bay_flow_angle;

/// Tolerance of the attitude condition's start and end \[s\], the event tolerance.
const HOLD_TOLERANCE_S: f64 = 1e-10;

/// What an event function watches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Watch {
    /// Ground impact (stop).
    Ground,
    /// `stop.stop_altitude_m` (stop).
    StopAltitude,
    /// `stop.stop_mach_below` (stop).
    StopMach,
    /// `stop.stop_dynamic_pressure_below_Pa` (stop).
    StopDynamicPressure,
    /// `stop.stop_attitude` held (stop).
    StopAttitude,
    /// `output.report_altitudes_m[k]` (record).
    ReportAltitude(usize),
}

/// The event set of one run: the watched quantities in index order, and the attitude
/// condition's hold.
pub(crate) struct Events<'a> {
    model: &'a Model,
    case: &'a TumSimCase,
    watches: Vec<Watch>,
    hold: Option<(AttitudeHold, HeldCondition)>,
}

impl<'a> Events<'a> {
    /// The events of `case`, the attitude condition's state at the start `(0, y0)`.
    pub(crate) fn new(model: &'a Model, case: &'a TumSimCase, y0: &State) -> Self {
        let s = &case.stop;
        let mut watches = vec![Watch::Ground];
        for (given, watch) in [
            (s.stop_altitude_m.is_some(), Watch::StopAltitude),
            (s.stop_mach_below.is_some(), Watch::StopMach),
            (
                s.stop_dynamic_pressure_below_pa.is_some(),
                Watch::StopDynamicPressure,
            ),
            (s.stop_attitude.is_some(), Watch::StopAttitude),
        ] {
            if given {
                watches.push(watch);
            }
        }
        watches.extend((0..case.output.report_altitudes_m.len()).map(Watch::ReportAltitude));
        let hold = s
            .stop_attitude
            .map(|a| (a, HeldCondition::new(a.hold_s, HOLD_TOLERANCE_S)));
        let events = Self {
            model,
            case,
            watches,
            hold,
        };
        if let Some((a, held)) = &events.hold {
            held.start(0.0, y0, |t, y| events.attitude_condition(a, t, y));
        }
        events
    }

    /// What event `index` watches.
    pub(crate) fn watch(&self, index: usize) -> Watch {
        self.watches[index]
    }

    /// What ended the integration: the watch of its Stop event, none at the end time.
    pub(crate) fn ended_by(&self, stop: &StopReason<N>) -> Option<Watch> {
        match stop {
            StopReason::Event(hit) => Some(self.watch(hit.index)),
            StopReason::ReachedEnd => None,
        }
    }

    /// The attitude condition c(t, y): it holds where c ≤ 0 (module docs).
    fn attitude_condition(&self, a: &AttitudeHold, t: f64, y: &State) -> f64 {
        let k = self.model.kinematics(t, y);
        let angle = bay_flow_angle(&self.model.bay_normal, &k.angles).to_degrees();
        let above_arming = a
            .armed_below_altitude_m
            .map_or(f64::NEG_INFINITY, |h| k.geodetic.height_m - h);
        (angle - a.max_bay_flow_angle_deg).max(above_arming)
    }
}

impl EventSet<N> for Events<'_> {
    fn len(&self) -> usize {
        self.watches.len()
    }
    fn value(&self, index: usize, t: f64, y: &State) -> f64 {
        let s = &self.case.stop;
        match self.watches[index] {
            Watch::Ground => self.model.altitude(t, y) - s.ground_altitude_m,
            Watch::StopAltitude => {
                self.model.altitude(t, y) - s.stop_altitude_m.unwrap_or(f64::NEG_INFINITY)
            }
            Watch::StopMach => {
                self.model.kinematics(t, y).aero.mach - s.stop_mach_below.unwrap_or(0.0)
            }
            Watch::StopDynamicPressure => {
                self.model.kinematics(t, y).aero.dynamic_pressure
                    - s.stop_dynamic_pressure_below_pa.unwrap_or(0.0)
            }
            Watch::StopAttitude => self.hold.as_ref().map_or(-1.0, |(_, h)| h.value(t)),
            Watch::ReportAltitude(k) => {
                self.model.altitude(t, y) - self.case.output.report_altitudes_m[k]
            }
        }
    }
    fn direction(&self, index: usize) -> Direction {
        match self.watches[index] {
            Watch::StopAttitude => Direction::Rising,
            _ => Direction::Falling,
        }
    }
    fn action(&self, index: usize) -> EventAction {
        match self.watches[index] {
            Watch::ReportAltitude(_) => EventAction::Record,
            _ => EventAction::Stop,
        }
    }
    fn observe_step(&self, step: &edl_ode::DenseStep<'_, N>) {
        if let Some((a, held)) = &self.hold {
            held.observe(step, |t, y| self.attitude_condition(a, t, y));
        }
    }
}
