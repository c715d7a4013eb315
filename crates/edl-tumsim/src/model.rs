//! The equations of motion of the tumbling rigid body.
//!
//! State y ∈ ℝ¹³ (all SI):
//!
//! | index | quantity |
//! |---|---|
//! | 0..3 | r, position of the centre of gravity in ECI axes \[m\] |
//! | 3..6 | v = ṙ, inertial velocity in ECI axes \[m/s\] |
//! | 6..10 | q = (q0, q1, q2, q3) = q_eci_body, scalar first: maps body components to ECI, v_eci = q ⊗ v_body ⊗ q* |
//! | 10..13 | ω = (p, q, r), body angular velocity with respect to inertial space, body axes \[rad/s\] |
//!
//! ECI and ECEF coincide at t = 0; the Earth rotates about +z at ω_E (C_ecef_eci = R3(ω_E t)).
//! For the flat Earth the "inertial" frame is the local NED frame at the initial ground point.
//!
//! Equations (DESIGN.md §4; Stratos III paper eq. 19; NASA/TM-2015-218675 conventions):
//! ```text
//! ṙ = v
//! v̇ = g_eci(r) + C_eci_body F_aero / m
//! q̇ = ½ q ⊗ (0, ω) + k (1 − |q|²) q            (k = 1 s⁻¹: constraint stabilisation)
//! ω̇ = I⁻¹ (M_cg − ω × I ω)                      (full inertia tensor)
//! ```
//! with the air-relative velocity v_air = v − ω_E × r − w_eci (w the wind, given in NED, the air
//! rotating with the Earth), expressed in body axes for the aerodynamics, and the air-relative
//! body rates ω_air = ω − C_body_eci ω_E driving the damping terms. The stabilisation term is
//! zero on the exact solution (|q| = 1) and pulls numerical drift of |q| back exponentially;
//! the quaternion is also normalised wherever it is used and on output.
//! Gravity is the case's [`GravityModel`] evaluated in ECEF and rotated to ECI (no centrifugal
//! term: the frame is inertial).

use std::cell::Cell;
use std::path::Path;

use edl_atmos::{Atmosphere, LoadedAtmosphere, LoadedWind, SoundingFiles};
use edl_core::constants::WGS84_OMEGA;
use edl_core::geodesy::{Ellipsoid, Geodetic, eci_to_ecef};
use edl_core::gravity::{Gravitation, GravityModel, wgs84_normal_gravity};
use edl_core::planet::{FastGeodetic, fast_geodetic};
use edl_core::rotation::{Euler321, quaternion_ned_from_body};
use edl_ode::OdeSystem;
use nalgebra::{Matrix3, Quaternion, Rotation3, SVector, UnitQuaternion, Vector3};

use crate::aero::{Aero, AeroResult};
use crate::case::{EarthModel, TumSimCase};
use crate::error::{CaseError, SimError};

/// Dimension of the state.
pub const N: usize = 13;
/// The state vector.
pub type State = SVector<f64, N>;

/// Gain k of the quaternion-norm stabilisation term \[1/s\].
pub const QUATERNION_STABILISATION_GAIN: f64 = 1.0;

/// Lowest altitude at which the atmosphere is queried \[m\]; below it the values at this altitude
/// are used (only trial stages of the step that crosses the ground go there).
const ATMOSPHERE_FLOOR_M: f64 = -5000.0;

/// Radius used for the flat Earth's latitude/longitude mapping \[m\].
const FLAT_EARTH_MAPPING_RADIUS_M: f64 = 6_371_000.0;

/// The geometry of the Earth model.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Frame {
    /// Ellipsoid (or sphere) rotating at `omega` about +z.
    Rotating { ellipsoid: Ellipsoid, omega: f64 },
    /// Flat ground, inertial NED frame at (lat0, lon0, 0).
    Flat { gravity: f64, lat0: f64, lon0: f64 },
}

/// Everything derived from a state at a time: the quantities reported and those the
/// equations of motion need.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kinematics {
    pub geodetic: Geodetic,
    /// C_ned_eci: maps ECI components to local NED components.
    pub c_ned_eci: Matrix3<f64>,
    /// Earth-relative velocity in NED \[m/s\].
    pub v_ned: Vector3<f64>,
    /// C_eci_body.
    pub c_eci_body: Matrix3<f64>,
    pub q_eci_body: UnitQuaternion<f64>,
    pub aero: AeroResult,
    /// Aerodynamic angles of the air-relative velocity (edl-core).
    pub angles: edl_core::aero::AeroAngles,
}

/// The dynamical system handed to edl-ode.
#[derive(Debug)]
pub(crate) struct Model {
    pub frame: Frame,
    gravity: GravityModel,
    atmosphere: LoadedAtmosphere,
    wind: LoadedWind,
    mass: f64,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    aero: Aero,
    /// Ground altitude \[m\] (atmosphere failures below it are ignored).
    ground_m: f64,
    /// First atmosphere failure seen by the right-hand side: (t, altitude).
    pub atmosphere_failure: Cell<Option<(f64, f64)>>,
    /// The parachute bay's outward normal, body axes, unit length (for the output only).
    pub bay_normal: Vector3<f64>,
}

impl Model {
    /// The model of a validated case; its sounding files are read through `soundings` (a file
    /// serving as atmosphere and wind is parsed once).
    pub(crate) fn new(
        case: &TumSimCase,
        base_dir: Option<&Path>,
        soundings: &mut SoundingFiles,
    ) -> Result<Model, SimError> {
        let frame = match case.earth {
            EarthModel::Wgs84 => Frame::Rotating {
                ellipsoid: Ellipsoid::WGS84,
                omega: WGS84_OMEGA,
            },
            EarthModel::Spherical {
                radius_m,
                rotation_rad_s,
            } => Frame::Rotating {
                ellipsoid: Ellipsoid::sphere(radius_m),
                omega: rotation_rad_s,
            },
            EarthModel::Flat { gravity_m_s2 } => Frame::Flat {
                gravity: gravity_m_s2,
                lat0: case.initial.latitude_deg.to_radians(),
                lon0: case.initial.longitude_deg.to_radians(),
            },
        };
        let inertia = case.body.inertia_kg_m2.tensor();
        let inertia_inv = inertia.try_inverse().ok_or_else(|| {
            SimError::Case(CaseError::invalid(
                "body.inertia_kg_m2",
                format!("{:?}", case.body.inertia_kg_m2),
                "is singular",
            ))
        })?;
        Ok(Model {
            frame,
            gravity: case.gravity,
            atmosphere: case
                .atmosphere
                .load_with(base_dir, soundings)
                .map_err(|e| SimError::AtmosphereSetup {
                    message: e.to_string(),
                })?,
            wind: case
                .wind
                .load_with(base_dir, &case.wind_perturbation, soundings)
                .map_err(|e| SimError::AtmosphereSetup {
                    message: e.to_string(),
                })?
                .with_ground(case.stop.ground_altitude_m),
            mass: case.body.mass_kg,
            inertia,
            inertia_inv,
            aero: Aero::build(&case.aero)?,
            ground_m: case.stop.ground_altitude_m,
            atmosphere_failure: Cell::new(None),
            bay_normal: Vector3::from(case.bay_normal_body).normalize(),
        })
    }

    /// Earth rotation vector in ECI (= ECEF) axes \[rad/s\].
    #[inline]
    fn omega_earth(&self) -> Vector3<f64> {
        match self.frame {
            Frame::Rotating { omega, .. } => Vector3::new(0.0, 0.0, omega),
            Frame::Flat { .. } => Vector3::zeros(),
        }
    }

    /// C_ecef_eci at time t (identity for the flat Earth, whose inertial frame is NED).
    #[inline]
    fn c_ecef_eci(&self, t: f64) -> Matrix3<f64> {
        match self.frame {
            Frame::Rotating { omega, .. } => eci_to_ecef(t, omega),
            Frame::Flat { .. } => Matrix3::identity(),
        }
    }

    /// Geodetic position of an ECI position at time t.
    #[inline]
    pub(crate) fn geodetic(&self, t: f64, r_eci: &Vector3<f64>) -> Geodetic {
        match self.frame {
            Frame::Rotating { ellipsoid, .. } => {
                ellipsoid.ecef_to_geodetic(&(self.c_ecef_eci(t) * r_eci))
            }
            Frame::Flat { lat0, lon0, .. } => Geodetic {
                latitude_rad: lat0 + r_eci.x / FLAT_EARTH_MAPPING_RADIUS_M,
                longitude_rad: lon0 + r_eci.y / (FLAT_EARTH_MAPPING_RADIUS_M * lat0.cos()),
                height_m: -r_eci.z,
            },
        }
    }

    /// Altitude only (for event functions).
    #[inline]
    pub(crate) fn altitude(&self, t: f64, y: &State) -> f64 {
        match self.frame {
            Frame::Flat { .. } => -y[2],
            Frame::Rotating { ellipsoid, omega } => {
                fast_geodetic(&ellipsoid, &(eci_to_ecef(t, omega) * position(y))).height_m
            }
        }
    }

    /// C_ned_eci at time t for a geodetic position.
    #[inline]
    fn c_ned_eci(&self, t: f64, g: &Geodetic) -> Matrix3<f64> {
        match self.frame {
            Frame::Rotating { ellipsoid, .. } => {
                let c_ecef_ned = ellipsoid.ned_to_ecef(g.latitude_rad, g.longitude_rad);
                c_ecef_ned.transpose() * self.c_ecef_eci(t)
            }
            Frame::Flat { .. } => Matrix3::identity(),
        }
    }

    /// Builds the initial state from the case's geodetic position, NED Earth-relative
    /// velocity, Euler angles and inertial body rates.
    pub(crate) fn initial_state(&self, case: &TumSimCase) -> State {
        let i = &case.initial;
        let g = Geodetic {
            latitude_rad: i.latitude_deg.to_radians(),
            longitude_rad: i.longitude_deg.to_radians(),
            height_m: i.altitude_m,
        };
        let (r_eci, c_eci_ned) = match self.frame {
            Frame::Rotating { ellipsoid, .. } => {
                // ECI = ECEF at t = 0.
                let r = ellipsoid.geodetic_to_ecef(&g);
                (r, ellipsoid.ned_to_ecef(g.latitude_rad, g.longitude_rad))
            }
            Frame::Flat { .. } => (Vector3::new(0.0, 0.0, -i.altitude_m), Matrix3::identity()),
        };
        let v_ned = Vector3::new(
            i.velocity_north_m_s,
            i.velocity_east_m_s,
            i.velocity_down_m_s,
        );
        let v_eci = c_eci_ned * v_ned + self.omega_earth().cross(&r_eci);
        let q_ned_body = quaternion_ned_from_body(&Euler321 {
            yaw_rad: i.yaw_deg.to_radians(),
            pitch_rad: i.pitch_deg.to_radians(),
            roll_rad: i.roll_deg.to_radians(),
        });
        let q_eci_ned =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(c_eci_ned));
        let q = (q_eci_ned * q_ned_body).into_inner();
        let mut y = State::zeros();
        y.fixed_rows_mut::<3>(0).copy_from(&r_eci);
        y.fixed_rows_mut::<3>(3).copy_from(&v_eci);
        y[6] = q.w;
        y[7] = q.i;
        y[8] = q.j;
        y[9] = q.k;
        y[10] = i.p_deg_s.to_radians();
        y[11] = i.q_deg_s.to_radians();
        y[12] = i.r_deg_s.to_radians();
        y
    }

    /// Atmosphere density and speed of sound at an altitude.
    ///
    /// US76 (and a sounding, US76 above its blending height) above its 1000 km top is vacuum. Below the ground (only trial stages of the step
    /// that crosses it go there) a failure is ignored. Any other failure (a sounding table left
    /// through its top, say) gives zero air for this evaluation and is recorded; the run then
    /// ends with [`SimError::Atmosphere`].
    #[inline]
    fn air(&self, t: f64, h: f64) -> (f64, f64) {
        match self.atmosphere.state(h.max(ATMOSPHERE_FLOOR_M)) {
            Ok(s) => (s.density_kg_m3, s.speed_of_sound_m_s),
            Err(_) if h < self.ground_m => (0.0, 0.0),
            Err(_) if h > 0.0 && matches!(self.atmosphere, LoadedAtmosphere::Us76(_)) => (0.0, 0.0),
            // a sounding is US76 above its blending height: vacuum above 1000 km as well
            Err(_) if h > 1e6 && matches!(self.atmosphere, LoadedAtmosphere::Sounding(_)) => {
                (0.0, 0.0)
            }
            Err(_) => {
                if self.atmosphere_failure.get().is_none() {
                    self.atmosphere_failure.set(Some((t, h)));
                }
                (0.0, 0.0)
            }
        }
    }

    /// Wind in ECI axes at a geodetic position.
    #[inline]
    fn wind_eci(&self, t: f64, g: &Geodetic) -> Vector3<f64> {
        if self.wind.is_calm() {
            return Vector3::zeros();
        }
        let w_ned = self.wind.wind_ned(g.height_m);
        self.c_ned_eci(t, g).transpose() * w_ned
    }

    /// Everything about the state at time t: geodetic position, attitude, air data, forces.
    pub(crate) fn kinematics(&self, t: f64, y: &State) -> Kinematics {
        let r = position(y);
        let v = velocity(y);
        let q_eci_body = attitude(y);
        let c_eci_body = q_eci_body.to_rotation_matrix().into_inner();
        let w = rates(y);
        let geodetic = self.geodetic(t, &r);
        let c_ned_eci = self.c_ned_eci(t, &geodetic);
        let we = self.omega_earth();
        let v_rel = v - we.cross(&r);
        let v_ned = c_ned_eci * v_rel;
        let v_air_eci = v_rel - self.wind_eci(t, &geodetic);
        let v_air_body = c_eci_body.transpose() * v_air_eci;
        let w_air = w - c_eci_body.transpose() * we;
        let (rho, a) = self.air(t, geodetic.height_m);
        let aero = self.aero.evaluate(&v_air_body, &w_air, rho, a);
        let angles = edl_core::aero::aero_angles(&v_air_body);
        Kinematics {
            angles,
            geodetic,
            c_ned_eci,
            v_ned,
            c_eci_body,
            q_eci_body,
            aero,
        }
    }

    /// Gravitation in ECEF. WGS-84 normal gravity is evaluated as edl-core's
    /// `wgs84_normal_gravitation` (−γ(φ, h) û − ω²(x, y, 0), Somigliana with height), but with
    /// the geodetic latitude and height from [`fast_geodetic`] instead of the iterative routine.
    #[inline]
    fn gravitation_ecef(&self, r_ecef: &Vector3<f64>) -> Vector3<f64> {
        match self.gravity {
            GravityModel::Wgs84Normal => {
                if r_ecef.norm_squared() == 0.0 {
                    return Vector3::zeros();
                }
                let fg = fast_geodetic(&Ellipsoid::WGS84, r_ecef);
                wgs84_normal_gravitation_fast(r_ecef, &fg)
            }
            other => other.acceleration(r_ecef),
        }
    }

    /// Time derivative of the state (the equations in the module documentation).
    ///
    /// The hot path: the altitude comes from [`fast_geodetic`] (no trigonometric functions),
    /// the ECI/ECEF rotation is computed once, and nothing is allocated.
    #[inline]
    pub(crate) fn derivative(&self, t: f64, y: &State) -> State {
        let r = position(y);
        let v = velocity(y);
        let qv = Quaternion::new(y[6], y[7], y[8], y[9]);
        let w = rates(y);
        let n2 = qv.norm_squared();
        let q_unit = UnitQuaternion::new_unchecked(qv / n2.sqrt());
        let c_eci_body = q_unit.to_rotation_matrix().into_inner();

        let (gravity_eci, force_b, moment_b) = match self.frame {
            Frame::Rotating { ellipsoid, omega } => {
                let c = eci_to_ecef(t, omega);
                let r_ecef = c * r;
                let has_aero = !matches!(self.aero, Aero::None);
                let normal_gravity = matches!(self.gravity, GravityModel::Wgs84Normal);
                // One geodetic conversion serves the gravity and the air data.
                let fg = (has_aero || normal_gravity).then(|| fast_geodetic(&ellipsoid, &r_ecef));
                let g_ecef = match (normal_gravity, fg) {
                    (true, Some(fg)) if ellipsoid == Ellipsoid::WGS84 => {
                        wgs84_normal_gravitation_fast(&r_ecef, &fg)
                    }
                    (true, _) => self.gravitation_ecef(&r_ecef),
                    _ => self.gravity.acceleration(&r_ecef),
                };
                let g = c.transpose() * g_ecef;
                match fg {
                    Some(fg) if has_aero => {
                        let we = Vector3::new(0.0, 0.0, omega);
                        let mut v_air_eci = v - we.cross(&r);
                        if !self.wind.is_calm() {
                            let w_ned = self.wind.wind_ned(fg.height_m);
                            v_air_eci -= c.transpose() * (fg.c_ecef_ned() * w_ned);
                        }
                        let c_body_eci = c_eci_body.transpose();
                        let (rho, a) = self.air(t, fg.height_m);
                        let res = self.aero.evaluate(
                            &(c_body_eci * v_air_eci),
                            &(w - c_body_eci * we),
                            rho,
                            a,
                        );
                        (g, res.force, res.moment)
                    }
                    _ => (g, Vector3::zeros(), Vector3::zeros()),
                }
            }
            Frame::Flat { gravity, .. } => {
                let g = Vector3::new(0.0, 0.0, gravity);
                if matches!(self.aero, Aero::None) {
                    (g, Vector3::zeros(), Vector3::zeros())
                } else {
                    let h = -r.z;
                    let mut v_air = v;
                    if !self.wind.is_calm() {
                        v_air -= self.wind.wind_ned(h);
                    }
                    let (rho, a) = self.air(t, h);
                    let res = self
                        .aero
                        .evaluate(&(c_eci_body.transpose() * v_air), &w, rho, a);
                    (g, res.force, res.moment)
                }
            }
        };

        let acc = gravity_eci + c_eci_body * (force_b / self.mass);
        let mut qdot = (qv * Quaternion::from_imag(w)) * 0.5;
        qdot += qv * (QUATERNION_STABILISATION_GAIN * (1.0 - n2));
        let h = self.inertia * w;
        let wdot = self.inertia_inv * (moment_b - w.cross(&h));

        let mut d = State::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&v);
        d.fixed_rows_mut::<3>(3).copy_from(&acc);
        d[6] = qdot.w;
        d[7] = qdot.i;
        d[8] = qdot.j;
        d[9] = qdot.k;
        d.fixed_rows_mut::<3>(10).copy_from(&wdot);
        d
    }
}

/// WGS-84 normal gravitation −γ(φ, h) û − ω²(x, y, 0) from a WGS-84 [`FastGeodetic`].
#[inline]
fn wgs84_normal_gravitation_fast(r_ecef: &Vector3<f64>, fg: &FastGeodetic) -> Vector3<f64> {
    let gamma = wgs84_normal_gravity(fg.sin_lat.atan2(fg.cos_lat), fg.height_m);
    let up = Vector3::new(fg.cos_lat * fg.cos_lon, fg.cos_lat * fg.sin_lon, fg.sin_lat);
    let w2 = WGS84_OMEGA * WGS84_OMEGA;
    -gamma * up - Vector3::new(w2 * r_ecef.x, w2 * r_ecef.y, 0.0)
}

impl OdeSystem<N> for Model {
    #[inline]
    fn rhs(&self, t: f64, y: &State) -> State {
        self.derivative(t, y)
    }
}

/// ECI position.
#[inline]
pub(crate) fn position(y: &State) -> Vector3<f64> {
    Vector3::new(y[0], y[1], y[2])
}

/// ECI velocity.
#[inline]
pub(crate) fn velocity(y: &State) -> Vector3<f64> {
    Vector3::new(y[3], y[4], y[5])
}

/// The (normalised) attitude q_eci_body.
#[inline]
pub(crate) fn attitude(y: &State) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(y[6], y[7], y[8], y[9]))
}

/// Inertial body rates.
#[inline]
pub(crate) fn rates(y: &State) -> Vector3<f64> {
    Vector3::new(y[10], y[11], y[12])
}

#[cfg(test)]
mod tests {
    use super::*;
    use edl_core::gravity::wgs84_normal_gravitation;

    #[test]
    fn fast_normal_gravity_matches_edl_core() {
        let e = Ellipsoid::WGS84;
        for lat_deg in [-89.0, -30.0, 0.0, 37.1, 60.0, 90.0] {
            for h in [0.0, 10_000.0, 100_000.0] {
                let r = e.geodetic_to_ecef(&Geodetic {
                    latitude_rad: f64::to_radians(lat_deg),
                    longitude_rad: 0.3,
                    height_m: h,
                });
                let fg = fast_geodetic(&e, &r);
                let a = wgs84_normal_gravitation_fast(&r, &fg);
                let b = wgs84_normal_gravitation(&r);
                // One Bowring iteration: the direction is good to ~1e-9 rad.
                assert!(
                    (a - b).norm() < 1e-9 * b.norm(),
                    "{lat_deg} {h}: {a} vs {b}"
                );
            }
        }
    }
}
