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
//! ## Case file
//! RON, starting `TumSimCase(` (format and example in [`case`]); every struct and every enum
//! variant with fields denies unknown fields, so a typo such as
//! `Dop853(rtol: 1e-8, atol: 1e-8, max_stepp_s: 0.001)` is a parse error with line and column.
//! Every number has a finite allowed range (DESIGN.md §5; the constants of [`case::limits`]),
//! checked by [`TumSimCase::validate`] before any run (by `edl check` and `edl run` alike); the
//! error names the file, line, column, field path, the value (at most 6 significant digits) and
//! the range: ``field `body.inertia_kg_m2.ixx` = 1e-300: must lie in [1e-10, 1e10] kg·m²``.
//!
//! | field | unit | default | allowed |
//! |---|---|---|---|
//! | `earth` | `Wgs84` \| `Spherical(radius_m:, rotation_rad_s:)` \| `Flat(gravity_m_s2:)` | `Wgs84` | radius [1e5, 1e8] m, rotation [−0.01, 0.01] rad/s, gravity [0, 100] m/s² |
//! | `gravity` | `J2(mu_m3_s2:, j2:, radius_m:)` \| `PointMass(mu_m3_s2:)` \| `Wgs84Normal` | J2, WGS-84 | μ [1e9, 1e18] m³/s², J2 [−0.1, 0.1], radius [1e5, 1e8] m |
//! | `atmosphere` | edl-atmos `AtmosphereModel` | `Us76` | `Exponential`: ρ0 [1e-9, 1000] kg/m³, H [100, 1e6] m, T [1, 10 000] K, M [0.001, 1] kg/mol; `Us76`: start ≤ 1e6 m, ground ≥ −5000 m; `Sounding(path:, format:, blending_height_m:)`: start ≤ 1e6 m, ground at or above the sounding's lowest level, blending height [100, 1e5] m |
//! | `wind` | `None` \| `Constant(north_m_s:, east_m_s:)` \| `ConstantFrom(speed_m_s:, from_deg:)` \| `Table(altitude_m:, north_m_s:, east_m_s:, surface_layer:)` \| `TableFrom(altitude_m:, speed_m_s:, from_deg:, surface_layer:)` \| `Sounding(path:, format:, surface_layer:)` | `None` | components [−1000, 1000] m/s, speeds [0, 1000] m/s, directions from [0, 360) deg clockwise from north, altitudes [−20 000, 1e7] m strictly increasing; `surface_layer`: `PowerLaw(exponent:)` [0, 1] or `LogLaw(roughness_length_m:)` [1e-5, 10] m, referred to `stop.ground_altitude_m`; a sounding file is read by `edl check` (edl-atmos [`edl_atmos::wind`], [`edl_atmos::sounding`]) |
//! | `wind_perturbation` | `(speed_factor:, rotation_deg:)` | `(1, 0)` | factor [0, 100], rotation [−360, 360] deg clockwise from north (edl-atmos [`edl_atmos::WindPerturbation`]) |
//! | `body.mass_kg` | kg | required | [0.001, 1e6] |
//! | `body.inertia_kg_m2.ixx`, `iyy`, `izz` | kg·m² | required | [1e-10, 1e10] |
//! | `body.inertia_kg_m2.ixy`, `ixz`, `iyz` | kg·m² | 0 | [−1e10, 1e10] |
//! | the inertia tensor | | | positive definite, principal moments obeying the triangle inequality, largest/smallest ≤ 1e6 |
//! | `aero.reference_area_m2` | m² | required | [1e-6, 1e4] |
//! | `aero.reference_diameter_m`, `span_m`, `chord_m` | m | required | [1e-4, 1000] |
//! | `aero.moment_reference_from_cg_m.x_m`, `y_m`, `z_m` | m | 0 | [−1000, 1000] |
//! | every coefficient (`Constant`, table values, series terms) | – | 0 | [−1e4, 1e4] |
//! | coefficient breakpoints `mach`, `alpha_total_deg` | –, deg | required | [0, 200], [0, 180], strictly increasing |
//! | `initial.latitude_deg` | deg | required | [−90, 90] |
//! | `initial.longitude_deg`, `yaw_deg`, `roll_deg` | deg | required, 0, 0 | [−360, 360] |
//! | `initial.pitch_deg` | deg | 0 | [−90, 90] |
//! | `initial.altitude_m` | m | required | [−20 000, 1e7], at or above `stop.ground_altitude_m`, at least 0.001 m above it unless climbing (`velocity_down_m_s` < 0); ≤ 1e6 with `Flat` or `Us76` |
//! | `initial.velocity_north_m_s`, `_east_`, `_down_` | m/s | 0 | [−30 000, 30 000] each, speed ≤ 30 000 |
//! | `initial.p_deg_s`, `q_deg_s`, `r_deg_s` | deg/s | 0 | [−1e5, 1e5] |
//! | `stop.end_time_s` | s | required | [0.001, 1e6] |
//! | `stop.ground_altitude_m` | m | 0 | [−20 000, 100 000] |
//! | `stop.stop_altitude_m` | m | none | [−20 000, 1e7] |
//! | `stop.stop_mach_below` | - | none | (0, 200]; ends the run falling through it |
//! | `stop.stop_dynamic_pressure_below_Pa` | Pa | none | (0, 1e8]; ends the run falling through it |
//! | `stop.stop_attitude` | `(max_bay_flow_angle_deg:, hold_s:, armed_below_altitude_m:)` ([`case::AttitudeHold`]) | none | (0, 180] deg, [0, 1e4] s (default 0), [−20 000, 1e7] m (default: everywhere); ends the run when the bay–flow angle has stayed at or below the limit (below the altitude) for `hold_s` |
//! | `integrator` | `Dop853(rtol:, atol:, max_step_s:)` \| `Dopri5(..)` \| `Rk4(step_s:)` | DOP853, 1e-10, 1e-10 | rtol [1e-14, 0.1], atol [1e-14, 10], steps [1e-6, 1e4] s; RK4: `end_time_s / step_s` ≤ `budget.max_steps` |
//! | `output.output_step_s` | s | 0.1 | [1e-6, 1e4], and ≥ `end_time_s` / 1e6 (the trajectory's size budget of 1e6 samples, [`MAX_TRAJECTORY_SAMPLES`]) |
//! | `output.oscillation_windows[].start_s`, `end_s` | s | required | [0, 1e6], end after start |
//! | `output.report_altitudes_m[]` | m | none | [−20 000, 1e7] |
//! | `budget` | `(max_steps:, max_wall_time_s:)` | 2 000 000, 120 s | [1, 1e9] steps, [0.001, 86 400] s |
//! | `bay_normal_body` | `(x, y, z)`, body axes | `(-1, 0, 0)` (the base) | length [0.001, 1000] (normalised); gives the column `bay_flow_angle_deg` ([`output`]) |
//!
//! ## Use
//! ```
//! use edl_tumsim::{TumSimCase, run};
//!
//! // A body spinning at 90°/s about its axis of symmetry, thrown north at 20 m/s from 1 km
//! // over a flat Earth without air: it lands after √(2h/g) at √(v₀² + 2gh), still spinning.
//! let case = TumSimCase::from_ron_str(
//!     r#"TumSimCase(
//!         earth: Flat(gravity_m_s2: 9.80665),
//!         body: (mass_kg: 10.0, inertia_kg_m2: (ixx: 0.2, iyy: 1.0, izz: 1.0)),
//!         aero: None,
//!         initial: (latitude_deg: 52.0, longitude_deg: 4.4, altitude_m: 1000.0,
//!                   velocity_north_m_s: 20.0, p_deg_s: 90.0),
//!         stop: (end_time_s: 60.0),
//!     )"#,
//!     "throw.ron",
//! )?;
//! let out = run(&case)?;
//! let end = &out.summary().end;
//! assert_eq!(out.summary().end_reason, "ground_impact");
//! let g: f64 = 9.80665;
//! assert!((end.time_s - (2.0 * 1000.0 / g).sqrt()).abs() < 1e-6); // 14.2806 s
//! assert!((end.speed_m_s - (20.0f64.powi(2) + 2.0 * g * 1000.0).sqrt()).abs() < 1e-6);
//! assert!((end.body_rates_deg_s[0] - 90.0).abs() < 1e-9);
//! println!("{}", out.print_report());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A case file is read with [`TumSimCase::from_path`] and run with [`run_in`] (its relative
//! file paths against its folder); `edl run case.ron --out dir` writes trajectory.csv,
//! events.csv, summary.json and plots.
#![warn(missing_docs)]

mod aero;
pub mod case;
pub mod error;
mod events;
pub mod model;
pub mod output;
mod run;

pub use case::TumSimCase;
pub use error::{CaseError, SimError};
pub use output::{COLUMNS, Event, EventKind, RunOutput, Sample, StateReport, Summary};
pub use run::{MAX_TRAJECTORY_SAMPLES, run, run_in, run_shared};
