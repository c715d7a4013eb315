//! The case's planet, release point and launch site: the edl-core [`Planet`] of
//! `earth.model`, the initial ECI state, and where a state lies (latitude, longitude, north
//! and east of the launch site, downrange).
//!
//! - `Spherical`: [`Planet::Sphere`] with ω = 0; `RotatingSphere`: the same sphere at
//!   `earth.rotation_rad_s`; `Wgs84`: [`Planet::Ellipsoid`] (WGS-84, `earth.rotation_rad_s`,
//!   `earth.gravity`); `Flat`: [`Planet::Flat`] with `earth.flat_g_m_s2`, its East-North-Up
//!   origin at the launch site when one is given, else at the ground point below the release.
//! - ECI and ECEF coincide at the release (t = `initial.time_s`): the planet's time is
//!   t − `initial.time_s`.
//! - The launch site is `launch_site` or, without it, the ground point `initial.range_m` back
//!   from the release point along the great circle of the initial heading
//!   ([`Downrange::point_along`]), so that the downrange at release is `initial.range_m`, as in
//!   the 2-D cases.
//! - A run may instead start from an [`InertialState`] (the combined flight of edl-flight hands
//!   the state of its 6DOF phase over): the ECI position and velocity at a time t ≥
//!   `initial.time_s`, in this same ECI frame (ECEF at `initial.time_s`), used as they are, bit
//!   for bit. `initial` then still places the release point, its heading and the launch site
//!   (the downrange and the north/east coordinates), and `initial.time_s` is still the release
//!   time of `TimeAfterRelease` triggers and of `integration.max_time_s`.

use edl_core::geodesy::Geodetic;
use edl_core::planet::{Downrange, Planet};
use nalgebra::Vector3;

use crate::case::{EarthModel, ParSimCase};

/// A state to start a run from instead of `initial`'s speed, flight-path angle and heading
/// ([`crate::run_from_state`]): time and ECI position and velocity, in the frame of the
/// crate documentation (ECI = ECEF at `initial.time_s`; the flat planet's East-North-Up).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct InertialState {
    /// Time \[s\], at or after `initial.time_s`.
    pub time_s: f64,
    /// ECI position \[m\].
    pub position_m: [f64; 3],
    /// ECI (inertial) velocity \[m/s\].
    pub velocity_m_s: [f64; 3],
}

/// Where an ECI position lies ([`InertialState::place`]): the trajectory columns of the same
/// names (crate documentation: launch site, north/east, range).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GroundPlace {
    /// Geodetic latitude \[deg\].
    pub latitude_deg: f64,
    /// Longitude \[deg\], (−180, 180].
    pub longitude_deg: f64,
    /// North of the launch site \[m\].
    pub north_m: f64,
    /// East of the launch site \[m\].
    pub east_m: f64,
    /// Downrange from the launch site along the initial heading \[m\] (within half a
    /// revolution of the launch site).
    pub range_m: f64,
}

impl InertialState {
    /// Where this state's position lies over the planet of `case` (a validated case), from
    /// its launch site: what the trajectory of a run of `case` reports for a row with this
    /// state (edl-flight places the rows of its 6DOF phase with it).
    pub fn place(&self, case: &ParSimCase) -> GroundPlace {
        let geo = Geometry::of(case);
        let r = Vector3::from(self.position_m);
        let p = geo.place(self.time_s, &r);
        GroundPlace {
            latitude_deg: p.latitude_deg,
            longitude_deg: p.longitude_deg,
            north_m: p.north,
            east_m: p.east,
            range_m: geo.range(geo.downrange_angle(self.time_s, &r, 0.0)),
        }
    }
}

/// Where a state lies.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Place {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub north: f64,
    pub east: f64,
}

/// The planet and the reference points of a case.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Geometry {
    pub planet: Planet,
    /// Release time (ECI = ECEF then) \[s\].
    pub t0: f64,
    pub release: Geodetic,
    pub heading: f64,
    pub site: Geodetic,
    pub downrange: Downrange,
}

impl Geometry {
    /// The geometry of a (validated) case.
    pub(crate) fn of(case: &ParSimCase) -> Self {
        let i = &case.initial;
        let e = &case.earth;
        let release = Geodetic::from_degrees(i.latitude_deg, i.longitude_deg, i.altitude_m);
        let heading = i.heading_deg.to_radians();
        let given_site = case
            .launch_site
            .as_ref()
            .map(|s| Geodetic::from_degrees(s.latitude_deg, s.longitude_deg, s.altitude_m));
        let planet = match e.model {
            EarthModel::Spherical => Planet::Sphere {
                radius_m: e.radius_m,
                mu_m3_s2: e.mu_m3_s2,
                omega_rad_s: 0.0,
            },
            EarthModel::RotatingSphere => Planet::Sphere {
                radius_m: e.radius_m,
                mu_m3_s2: e.mu_m3_s2,
                omega_rad_s: e.rotation_rad_s,
            },
            EarthModel::Wgs84 => Planet::Ellipsoid {
                ellipsoid: edl_core::geodesy::Ellipsoid::WGS84,
                omega_rad_s: e.rotation_rad_s,
                gravity: e.gravity,
            },
            EarthModel::Flat => {
                let origin = given_site.unwrap_or(release);
                Planet::Flat {
                    gravity_m_s2: e.flat_g_m_s2,
                    origin_latitude_rad: origin.latitude_rad,
                    origin_longitude_rad: origin.longitude_rad,
                }
            }
        };
        let site = given_site.unwrap_or_else(|| {
            if i.range_m == 0.0 {
                Geodetic::new(release.latitude_rad, release.longitude_rad, 0.0)
            } else {
                Downrange::point_along(&planet, &release, heading, -i.range_m)
            }
        });
        Geometry {
            planet,
            t0: i.time_s,
            release,
            heading,
            site,
            downrange: Downrange::new(&planet, &release, heading, &site),
        }
    }

    /// The initial state (ECI position and velocity) from the case's release point, speed,
    /// flight-path angle and heading relative to the rotating planet.
    pub(crate) fn initial_state(&self, case: &ParSimCase) -> [f64; 6] {
        let i = &case.initial;
        let (r, v) = self.planet.initial_state(
            &self.release,
            i.speed_m_s,
            i.flight_path_angle_deg.to_radians(),
            self.heading,
        );
        [r.x, r.y, r.z, v.x, v.y, v.z]
    }

    /// The time and ECI state a run starts from: `start` as it is, or the case's release
    /// ([`Geometry::initial_state`]) at `initial.time_s`.
    pub(crate) fn start(
        &self,
        case: &ParSimCase,
        start: Option<&InertialState>,
    ) -> (f64, [f64; 6]) {
        match start {
            Some(s) => {
                let (r, v) = (s.position_m, s.velocity_m_s);
                (s.time_s, [r[0], r[1], r[2], v[0], v[1], v[2]])
            }
            None => (case.initial.time_s, self.initial_state(case)),
        }
    }

    /// Latitude, longitude, north and east of the launch site at time `t` of ECI position `r`.
    pub(crate) fn place(&self, t: f64, r: &Vector3<f64>) -> Place {
        let g = self.planet.geodetic(t - self.t0, r);
        let (north, east) = self.planet.north_east(&self.site, &g);
        Place {
            latitude_deg: g.latitude_rad.to_degrees(),
            longitude_deg: g.longitude_rad.to_degrees(),
            north,
            east,
        }
    }

    /// The unwrapped downrange angle of ECI position `r` at time `t` next to `reference`.
    #[inline]
    pub(crate) fn downrange_angle(&self, t: f64, r: &Vector3<f64>, reference: f64) -> f64 {
        self.downrange.angle(t - self.t0, r, reference)
    }

    /// [`Geometry::downrange_angle`] and the distance of the position's planet-fixed projection
    /// onto the great circle's plane from the centre ([`Downrange::angle_and_radius`]).
    #[inline]
    pub(crate) fn downrange_angle_and_radius(
        &self,
        t: f64,
        r: &Vector3<f64>,
        reference: f64,
    ) -> (f64, f64) {
        self.downrange.angle_and_radius(t - self.t0, r, reference)
    }

    /// The downrange \[m\] of an unwrapped angle.
    #[inline]
    pub(crate) fn range(&self, angle: f64) -> f64 {
        self.downrange.distance(angle)
    }
}
