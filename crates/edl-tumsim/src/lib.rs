//! # edl-tumsim: TumSim, the 6DOF tumbling-body simulator
//!
//! A rigid body in free fall through the atmosphere of a rotating Earth: the TumSim tool of
//! "Flight Simulations of the Stratos III Parachute Recovery System" (IAC 2018, section III),
//! reformulated without singularities (DESIGN.md §4) and verified against NASA's 6DOF
//! check-cases (NASA/TM-2015-218675).
//!
//! ## Formulation
//! - State (13 components, [`model`]): ECI position and velocity of the centre of gravity,
//!   attitude quaternion q_eci_body (maps body components to ECI components, scalar first),
//!   body rates with respect to inertial space in body axes. Translational motion is Newton's
//!   law in the inertial frame; rotational motion is Euler's equation with the full inertia
//!   tensor, ω̇ = I⁻¹(M − ω × Iω) (paper eq. 19); the quaternion kinematics
//!   q̇ = ½ q ⊗ (0, ω) carry a constraint-stabilisation term k(1 − |q|²)q, and the quaternion
//!   is normalised wherever it is used and on output.
//! - Earth ([`case::EarthModel`]): WGS-84 rotating ellipsoid, a sphere (rotating or not), or
//!   a flat non-rotating ground (tests). ECI and ECEF coincide at t = 0.
//! - Gravity: J2, WGS-84 normal gravity or point mass (edl-core's `GravityModel`).
//! - Atmosphere: any edl-atmos model (US76 by default), rotating with the Earth; wind over
//!   altitude in local NED (edl-atmos `WindProfile`).
//! - Aerodynamics ([`case::AeroModel`]): drag only (spheres), the paper's axisymmetric
//!   model (eqs. 10-18: C_X, C_Zα, C_Ypα, C_l, C_lp, C_mα, C_mq as Mach × α_t tables, constants
//!   or the paper's series in ε = sin α_t), or a general body-axis model (C_X … C_nr, span
//!   and chord). The moment reference point may be apart from the centre of gravity. Damping
//!   uses the body rates relative to the air (inertial rates minus Earth rotation). Zero
//!   airspeed gives zero force and moment, never a division by zero.
//! - Integration: edl-ode's DOP853 (default, rtol = atol = 1e-10), DOPRI5 or RK4; events for
//!   ground impact, a stop altitude and report altitudes, located on the dense output.
//!
//! ## Use
//! ```no_run
//! let case = edl_tumsim::TumSimCase::from_path(std::path::Path::new("examples/stratos3_tumsim.ron"))?;
//! let out = edl_tumsim::run(&case)?;
//! println!("{}", out.print_report());
//! out.write_trajectory_csv(std::fs::File::create("trajectory.csv")?)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod aero;
pub mod case;
pub mod error;
pub mod model;
pub mod output;
mod run;

pub use case::TumSimCase;
pub use error::{CaseError, SimError};
pub use output::{COLUMNS, Event, EventKind, RunOutput, Sample, StateReport, Summary};
pub use run::{MAX_TRAJECTORY_SAMPLES, run, run_in};
