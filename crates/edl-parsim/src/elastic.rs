//! The canopy and the body on elastic lines: the two-mass equations of motion of a stage's
//! deployment ([`crate::deployment`] for the sequence, the line law and the parameters).
//!
//! State (12 components): the body's ECI position r_b and inertial velocity v_b, then the
//! canopy's position and velocity relative to the body, Δr = r_c − r_b and Δv = v_c − v_b.
//! The relative components are integrated as such: the stretch of the lines, centimetres on a
//! separation of metres, is then resolved by the error control instead of being the difference
//! of two positions of 6 400 km.
//!
//! With d = |Δr|, û = Δr/d, the tension T(d, ḋ) of [`crate::deployment::Riser::tension`],
//! ḋ = û·Δv, and the air-relative velocities v_air,b and v_air,c at each mass (the body's
//! and the canopy's own height, wind and air):
//!
//! - body: v̇_b = g(r_b) − (ρ_b |v_air,b| C_DA_b / 2m_b)·v_air,b + (T/m_b)·û, C_DA_b the body's
//!   drag area (when it acts) and that of the other stages' canopies (attached to the body as
//!   in the rigid model, [`crate::model`]);
//! - canopy: (m_c + m_a)·v̇_c = m_c·g(r_c) − ½ρ_c |v_air,c| C_DA_c·v_air,c − T·û − ṁ_a·v_air,c,
//!   C_DA_c = C_D(M_c)·S0·a(t) by the stage's opening law a(t) ([`crate::opening`]) from line
//!   stretch on, the pack's drag area before it; m_a the optional added mass.
//!
//! The reported load of the stage is the line tension T (the load the riser carries into the
//! body); the `Paper` model's triangle C_k, a stand-in in the rigid model for the opening
//! dynamics that this model computes, is not applied to it. The body's deceleration is
//! (body drag + other canopies + T)/m_b.
//!
//! **Integration.** The taut lines are stiff: the axial mode's frequency ω = √(k/μ) is
//! 10²–10⁴ rad/s against the trajectory's seconds. The phase is integrated with edl-ode's
//! `Bdf` (the NDFs of `ode15s`) limited to order 2: the NDF2 is A-stable, so that the lightly
//! damped axial oscillation (eigenvalues near the imaginary axis, where the NDFs of orders 3 to
//! 5 are not stable) does not limit the step once it has decayed; while it is alive, the error
//! control resolves it. The Jacobian is by forward differences (13 right-hand sides), kept
//! across steps (edl-ode). The run's `stats` report the steps, Jacobian evaluations and LU
//! factorisations of these phases.
//!
//! **Error control.** The case's `rtol` applies to every component; its `atol` to the body's.
//! The canopy's position and velocity relative to the body are measured against the line
//! length and the body's speed: their absolute tolerances are at least `rtol`·L and
//! `rtol`·|v_b| (|v_b| at the phase's start). Against zero (the case's `atol`, 5e-8 by
//! default) the relative velocity's residual oscillation, long after it has stopped mattering,
//! would hold the steps at the snatch's size; and the jump of the damping force c·ẋ each time
//! the slack lines stretch again (a discontinuity of the acceleration) would need steps below
//! the smallest usable one at tight tolerances. The Stratos III example
//! (`examples/stratos3_elastic.ron`) at the default tolerances (rtol 5e-5) against rtol 1e-10:
//!
//! | | default | rtol 1e-10 | difference |
//! |---|---|---|---|
//! | drogue snatch load | 1383.372 N | 1384.180 N | −5.8e-4 |
//! | drogue peak load | 1424.213 N | 1423.589 N | +4.4e-4 |
//! | main snatch load | 1463.803 N | 1464.619 N | −5.6e-4 |
//! | main peak load | 1512.664 N | 1513.048 N | −2.5e-4 |
//! | landing time | 316.67801 s | 316.67838 s | −3.7e-4 s |
//! | steps on elastic lines | 593 | 26 883 | |
//!
//! (with the case's `atol` on the relative components instead: 2231 steps, differences up to
//! 2.4e-4; and a run at rtol 1e-10 fails, its step size underflowing at the first re-stretch).

use edl_core::constants::G0;
use nalgebra::{SVector, Vector3};

use crate::case::ParSimCase;
use crate::deployment::Riser;
use crate::geometry::Geometry;
use crate::model::{
    Air, CanopyAero, Diag, ElasticPhase, Model, PhaseConfig, Q_DECEL, Q_STAGE0, Q_TOTAL, State,
    position, velocity,
};
use crate::opening::AreaLaw;
use crate::phase_system::PhaseSystem;

/// The two-mass state: r_b, v_b, Δr, Δv.
pub(crate) type TwoMassState = SVector<f64, 12>;

/// The state of the lines at one instant, for the outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct LineState {
    /// Tension \[N\].
    pub tension_n: f64,
    /// Strain (d − L)/L (negative while slack) \[-\].
    pub strain: f64,
    /// The canopy's Earth-relative speed \[m/s\].
    pub canopy_speed_m_s: f64,
    /// The canopy's vertical speed (positive up) \[m/s\].
    pub canopy_vertical_speed_m_s: f64,
    /// The canopy's altitude \[m\].
    pub canopy_altitude_m: f64,
}

impl LineState {
    /// The lines of a canopy that moves with the body (the rigid model): no tension or strain
    /// reported, the canopy's motion the body's.
    pub(crate) fn with_body(d: &Diag) -> Self {
        LineState {
            tension_n: 0.0,
            strain: 0.0,
            canopy_speed_m_s: d.speed,
            canopy_vertical_speed_m_s: d.v_v,
            canopy_altitude_m: d.altitude,
        }
    }
}

/// The two-mass system of a phase with a stage on elastic lines.
#[derive(Debug)]
pub(crate) struct ElasticModel<'a> {
    /// The body alone: its mass m_b, the elastic stage's canopy not on it.
    pub body: Model<'a>,
    stage: usize,
    canopy: CanopyAero<'a>,
    law: AreaLaw,
    stretched: bool,
    pack_drag_area: f64,
    pub riser: Riser,
    /// m_a/(ρ·a^{3/2}) = k_a·(4/3)·π·(S0/π)^{3/2} \[m³\], when the added mass is modelled.
    added_mass_volume: Option<f64>,
}

/// The body's state, and the canopy's (absolute), of a two-mass state.
#[inline]
pub(crate) fn split(y: &TwoMassState) -> (State, State) {
    let body = State::from_fn(|i, _| y[i]);
    let canopy = State::from_fn(|i, _| y[i] + y[i + 6]);
    (body, canopy)
}

/// The two-mass state of a body and a canopy (absolute states).
#[inline]
pub(crate) fn join(body: &State, canopy: &State) -> TwoMassState {
    TwoMassState::from_fn(|i, _| {
        if i < 6 {
            body[i]
        } else {
            canopy[i - 6] - body[i - 6]
        }
    })
}

impl<'a> ElasticModel<'a> {
    /// The system of a phase whose configuration has a stage on elastic lines, in a run of
    /// mass `mass` (the body and the canopy together); `None` when that stage has no
    /// deployment.
    pub(crate) fn new(
        case: &'a ParSimCase,
        geo: &'a Geometry,
        air: &'a Air,
        canopies: &'a [CanopyAero<'a>],
        mass: f64,
        cfg: &PhaseConfig,
        elastic: ElasticPhase,
    ) -> Option<Self> {
        let k = elastic.stage;
        let stage = case.stages.get(k)?;
        let deployment = stage.deployment.as_ref()?;
        let riser = Riser::of(deployment, stage.line_length_m.unwrap_or(1.0), mass);
        let s0 = stage.nominal_area_m2();
        Some(ElasticModel {
            body: Model::new(&case.body, geo, air, canopies, riser.body_mass_kg, cfg),
            stage: k,
            canopy: canopies[k],
            law: cfg.laws[k],
            stretched: elastic.stretched,
            pack_drag_area: deployment
                .ejection
                .as_ref()
                .map_or(0.0, |e| e.pack_drag_area_m2),
            riser,
            added_mass_volume: deployment.added_mass_coefficient.map(|k_a| {
                k_a * 4.0 / 3.0 * std::f64::consts::PI * (s0 / std::f64::consts::PI).powf(1.5)
            }),
        })
    }

    /// (tension, unit vector from the body to the canopy, separation) of a state.
    #[inline]
    fn line(&self, y: &TwoMassState) -> (f64, Vector3<f64>, f64) {
        let dr = Vector3::new(y[6], y[7], y[8]);
        let dv = Vector3::new(y[9], y[10], y[11]);
        let d = dr.norm();
        if d <= self.riser.length_m {
            return (0.0, Vector3::zeros(), d);
        }
        let u = dr / d;
        (self.riser.tension(d, u.dot(&dv)), u, d)
    }

    /// The line tension of a state \[N\].
    #[inline]
    pub(crate) fn tension(&self, y: &TwoMassState) -> f64 {
        self.line(y).0
    }

    /// The lines and the canopy at a state, for the outputs.
    pub(crate) fn line_state(&self, y: &TwoMassState) -> LineState {
        let (t, _, d) = self.line(y);
        let (_, canopy) = split(y);
        let (h, v_rel, _) = self.body.velocities(&canopy);
        let up = self.body.geo.planet.local(&position(&canopy)).up;
        LineState {
            tension_n: t,
            strain: (d - self.riser.length_m) / self.riser.length_m,
            canopy_speed_m_s: v_rel.norm(),
            canopy_vertical_speed_m_s: v_rel.dot(&up),
            canopy_altitude_m: h,
        }
    }

    /// All outputs at (t, y): the body's, with the tension as the stage's load.
    pub(crate) fn diag(&self, t: f64, y: &TwoMassState, theta_ref: f64, loads: &mut [f64]) -> Diag {
        let (body, _) = split(y);
        let mut d = self.body.diag(t, &body, theta_ref, loads);
        let tension = self.tension(y);
        loads[self.stage] = tension;
        d.total_force += tension;
        d.decel_g = d.total_force / (self.riser.body_mass_kg * G0);
        d
    }

    /// The canopy's drag-area fraction a(t) (0 before line stretch).
    #[inline]
    fn area(&self, t: f64) -> f64 {
        if self.stretched {
            self.law.factor(t)
        } else {
            0.0
        }
    }
}

impl edl_ode::OdeSystem<12> for ElasticModel<'_> {
    fn rhs(&self, t: f64, y: &TwoMassState) -> TwoMassState {
        let (body, canopy) = split(y);
        let fb = self.body.rhs(t, &body);
        let (tension, u, _) = self.line(y);
        let ab = Vector3::new(fb[3], fb[4], fb[5]) + u * (tension / self.riser.body_mass_kg);
        let (h, _, va) = self.body.velocities(&canopy);
        let (rho, sound) = self.body.air_at(h);
        let speed = va.norm();
        let mach = if sound > 0.0 { speed / sound } else { 0.0 };
        let area = self.area(t);
        let cda = if self.stretched {
            self.canopy.cds(mach) * area
        } else {
            self.pack_drag_area
        };
        // the area's rate only with an added mass (its growth's momentum term)
        let (m_a, m_a_rate) = match self.added_mass_volume {
            Some(vol) if area > 0.0 => {
                let root = area.sqrt();
                let rate = self.law.rate(t);
                (vol * rho * area * root, 1.5 * vol * rho * root * rate)
            }
            _ => (0.0, 0.0),
        };
        let m_c = self.riser.canopy_mass_kg;
        let force = self.body.gravity(&position(&canopy)) * m_c
            - va * (0.5 * rho * speed * cda + m_a_rate)
            - u * tension;
        let ac = force / (m_c + m_a);
        let rel = ac - ab;
        TwoMassState::from_fn(|i, _| match i {
            0..3 => y[i + 3],
            3..6 => ab[i - 3],
            6..9 => y[i + 3],
            _ => rel[i - 9],
        })
    }
}

impl PhaseSystem<12> for ElasticModel<'_> {
    fn geo(&self) -> &Geometry {
        self.body.geo
    }
    #[inline]
    fn body_state(&self, y: &TwoMassState) -> State {
        split(y).0
    }
    #[inline]
    fn canopy_state(&self, y: &TwoMassState) -> Option<State> {
        Some(split(y).1)
    }
    fn quantities(&self, t: f64, y: &TwoMassState, loads: &mut [f64], out: &mut [f64]) -> f64 {
        let (body, _) = split(y);
        let altitude = self.body.quantities(t, &body, loads, out);
        let tension = self.tension(y);
        loads[self.stage] = tension;
        out[Q_STAGE0 + self.stage] = tension;
        out[Q_TOTAL] += tension;
        out[Q_DECEL] = out[Q_TOTAL] / (self.riser.body_mass_kg * G0);
        altitude
    }
    #[inline]
    fn altitude(&self, y: &TwoMassState) -> f64 {
        self.body.altitude(&split(y).0)
    }
    #[inline]
    fn mach_q(&self, y: &TwoMassState) -> (f64, f64) {
        self.body.mach_q(&split(y).0)
    }
    fn awaits_line_stretch(&self) -> bool {
        !self.stretched
    }
    #[inline]
    fn line_gap(&self, y: &TwoMassState) -> f64 {
        Vector3::new(y[6], y[7], y[8]).norm() - self.riser.length_m
    }
    fn take_air_error(&self) -> Option<(f64, edl_atmos::AtmosError)> {
        self.body.air_error.take()
    }
}

/// The centre-of-mass velocity of body and canopy (the rigid model's velocity at the join).
pub(crate) fn joined_velocity(riser: &Riser, body: &State, canopy: &State) -> Vector3<f64> {
    let (m_b, m_c) = (riser.body_mass_kg, riser.canopy_mass_kg);
    (velocity(body) * m_b + velocity(canopy) * m_c) / (m_b + m_c)
}
