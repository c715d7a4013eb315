//! What the recorder ([`crate::recorder`]) and the event functions ([`crate::events`]) need of
//! a phase's equations of motion, so that one recorder and one event set serve both: the rigid
//! point mass ([`crate::model::Model`], 6 states) and the canopy and body on elastic lines
//! ([`crate::elastic::ElasticModel`], 12 states). Every output quantity is the body's; the
//! canopy's state is kept beside the body's rows while the lines are elastic.

use edl_ode::OdeSystem;
use nalgebra::SVector;

use crate::geometry::Geometry;
use crate::model::State;

/// A phase's equations of motion as the recorder and the events see them.
pub(crate) trait PhaseSystem<const N: usize>: OdeSystem<N> {
    /// The run's geometry (downrange angles of the rows).
    fn geo(&self) -> &Geometry;
    /// The body's ECI position and velocity in a state.
    fn body_state(&self, y: &SVector<f64, N>) -> State;
    /// The canopy's ECI position and velocity while it is a mass of its own.
    fn canopy_state(&self, y: &SVector<f64, N>) -> Option<State>;
    /// The summary quantities at (t, y) into `out` (indices `Q_*` of [`crate::model`]), the
    /// stages' reported loads into `loads`; returns the body's altitude.
    fn quantities(&self, t: f64, y: &SVector<f64, N>, loads: &mut [f64], out: &mut [f64]) -> f64;
    /// The body's altitude.
    fn altitude(&self, y: &SVector<f64, N>) -> f64;
    /// The body's (Mach, dynamic pressure).
    fn mach_q(&self, y: &SVector<f64, N>) -> (f64, f64);
    /// Whether the lines may stretch (an event where [`Self::line_gap`] rises through zero).
    fn awaits_line_stretch(&self) -> bool {
        false
    }
    /// Separation minus line length \[m\]: rises through zero at line stretch.
    fn line_gap(&self, _y: &SVector<f64, N>) -> f64 {
        0.0
    }
    /// The first atmosphere failure its right-hand side met (taken: the next call is `None`).
    fn take_air_error(&self) -> Option<(f64, edl_atmos::AtmosError)>;
}
