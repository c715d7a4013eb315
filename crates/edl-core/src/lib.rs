//! edl-core: physics primitives shared by the edl simulators.
//!
//! Everything here is SI (metres, seconds, kilograms, radians) and allocation-free on the hot
//! path. The modules are:
//!
//! - [`constants`]: WGS-84 and spherical-Earth constants, standard gravity, with sources.
//! - [`geodesy`]: geodetic ⇄ ECEF on an ellipsoid (WGS-84 or a sphere), the local NED frame and
//!   the ECI/ECEF rotation.
//! - [`gravity`]: point-mass, J2 and WGS-84 normal gravitation behind one trait.
//! - [`planet`]: the planet of a simulation (sphere, rotating ellipsoid, flat): height, local
//!   frame, gravity, initial state, distance and bearing from a launch site, downrange.
//! - [`tangent_plane`]: the azimuthal equidistant tangent plane about a point (east/north ⇄
//!   latitude/longitude) and Vincenty's direct geodesic, for landing dispersions.
//! - [`rotation`]: 3-2-1 Euler angles, direction cosine matrices and quaternions with the
//!   NASA NESC convention (body x forward, y right, z down, relative to NED), quaternion
//!   kinematics.
//! - [`aero`]: total angle of attack, aerodynamic roll angle, the paper's T_AB, Mach number and
//!   dynamic pressure.
//! - [`interpolation`]: the one linear interpolation of the workspace (segment search with a
//!   hint, explicit clamp/extrapolate/reject policy outside the samples).
//! - [`table`]: validated, serde-friendly 1-D and 2-D linear interpolation tables.
//! - [`heating`]: Sutton–Graves stagnation-point heat flux.
//! - [`source_location`]: file/line/column of a field path in a RON case file, for the
//!   simulators' error messages.
//! - [`case_error`]: the error of a rejected case file ([`case_error::CaseError`], with its
//!   location) and the one RON reading of case files shared by ParSim and TumSim.
//! - [`limits`]: allowed ranges of case-file numbers ([`limits::Bounds`]) and the 6-digit
//!   number format of messages.
//! - [`budget`]: the step and wall-clock budget of one run.
//! - [`warning`]: legal but suspicious cases, reported beside the results.
//! - [`finite`]: finite-number checks of outputs.
//! - [`error`]: the crate's error type [`CoreError`].
//!
//! # Example
//! ```
//! use edl_core::aero::aero_angles;
//! use edl_core::geodesy::{Ellipsoid, Geodetic};
//! use edl_core::gravity::{Gravitation, GravityModel};
//! use edl_core::rotation::{Euler321, quaternion_ned_from_body};
//! use nalgebra::Vector3;
//!
//! // NESC check-case start: latitude 0, longitude 0, 30 000 ft.
//! let r = Ellipsoid::WGS84.geodetic_to_ecef(&Geodetic::from_degrees(0.0, 0.0, 9144.0));
//! let g = GravityModel::j2_wgs84().acceleration(&r);
//! assert!((g.norm() - 9.7860).abs() < 1e-3);
//!
//! // A body pitched 30° nose down, falling vertically at 50 m/s in still air.
//! let q_ned_body = quaternion_ned_from_body(&Euler321::from_degrees(0.0, -30.0, 0.0));
//! let v_air_body = q_ned_body.inverse() * Vector3::new(0.0, 0.0, 50.0);
//! let angles = aero_angles(&v_air_body);
//! assert!((angles.alpha_total_rad.to_degrees() - 60.0).abs() < 1e-9);
//! ```
#![warn(missing_docs)]

pub mod aero;
pub mod budget;
pub mod case_error;
pub mod constants;
pub mod error;
pub mod finite;
pub mod geodesy;
pub mod gravity;
pub mod heating;
pub mod interpolation;
pub mod limits;
pub mod planet;
pub mod rotation;
pub mod source_location;
pub mod table;
pub mod tangent_plane;
pub mod warning;

pub use error::CoreError;
