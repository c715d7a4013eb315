//! # edl-flight: one flight from tumbling free fall to touchdown
//!
//! The source paper's third recommendation (section VII of "Flight Simulations of the Stratos
//! III Parachute Recovery System", DARE, IAC 2018) is to combine TumSim and ParSim in a single
//! tool. A flight is a 6DOF phase — TumSim's rigid body, mass properties and aerodynamics, from
//! release until a hand-off event — followed by ParSim's 3DOF phases under the parachute stages
//! to touchdown, on one planet, in one atmosphere and one wind. The state is handed over in one
//! frame, position and velocity bit for bit, and the attitude at the hand-off is reported: does
//! the parachute bay face away from the flow when the drogue fires (the paper's section V.ii)?
//!
//! ```
//! use edl_flight::{FlightCase, run};
//!
//! // A 4 kg sphere released at rest at 3 km over a non-rotating Earth; at 2 km its canopy
//! // opens at once, and it lands at the terminal speed √(2 m g / (ρ Σ C_D·S)).
//! let case = FlightCase::from_ron_str(
//!     r#"FlightCase(
//!         free_fall: (
//!             body: (mass_kg: 4.0, inertia_kg_m2: (ixx: 0.01, iyy: 0.01, izz: 0.01)),
//!             aero: Drag(reference_area_m2: 0.0176715, cd: Constant(0.5)),
//!             initial: (latitude_deg: 0.0, longitude_deg: 0.0, altitude_m: 3000.0),
//!             integrator: Dopri5(rtol: 1e-9, atol: 1e-9),
//!         ),
//!         descent_body: (mass_kg: 4.0, diameter_m: 0.15, nose_radius_m: 0.075,
//!                        drag: Constant(cd: 0.5)),
//!         stages: [(name: "main", area_m2: 1.5, cd0: 0.8,
//!                   trigger: AltitudeBelow(altitude_m: 2000.0), inflation: Instant)],
//!     )"#,
//!     "drop.ron",
//! )?;
//! let out = run(&case)?;
//! let handoff = out.handoff();
//! assert!((handoff.altitude_m - 2000.0).abs() < 1e-6);
//! // the canopies start from the free fall's last state, bit for bit
//! let start = &out.canopies.events()[0].state;
//! assert_eq!(start[..3], handoff.position_eci_m);
//! assert_eq!(start[3..], handoff.velocity_eci_m_s);
//! assert!(out.summary().descent.landing.speed_m_s > 7.0);
//! println!("{}", out.print_report());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A case file is read with [`FlightCase::from_path`] and run with [`run_in`]; `edl run
//! flight.ron --out dir` writes trajectory.csv, events.csv and summary.json; `edl check`
//! validates it; a study addresses its parameters by path (`free_fall.body.mass_kg`,
//! `stages[name=drogue].trigger.AltitudeBelow.altitude_m`).
//!
//! ## The two phases
//! - The 6DOF phase is TumSim's model (edl-tumsim's crate docs: ECI position and velocity,
//!   attitude quaternion, inertial body rates; Euler's equations; the paper's aerodynamics).
//! - The hand-off is the first stage's trigger: `AltitudeBelow` (below the release altitude,
//!   falling through it), `TimeAfterRelease` / `TimeAfterPrevious` (after the release),
//!   `MachBelow`, `DynamicPressureBelow` (a downward crossing after the release: "after the
//!   peak"), or `FirstOf` them, each located by TumSim's events to 1e-10 s; or, when
//!   `free_fall.attitude_handoff` is given, the attitude condition if it comes first: the
//!   angle between the bay normal and the air-relative flow at or below a value (and the
//!   altitude at or below an arming altitude) without a break for a stated time, as a
//!   deployment sensor decides, with the first stage's trigger as its back-up. The summary's
//!   `handoff.reason` says which ended the free fall; the attitude is *reported* and
//!   *checked* at the hand-off ([`handoff`]).
//! - The canopy phases are ParSim's model (edl-parsim's crate docs), started at the hand-off
//!   from TumSim's last ECI state; the first stage's trigger fires at that instant, the later
//!   stages trigger as ParSim triggers them; `TimeAfterRelease` counts from the flight's
//!   release (t = 0).
//! - One frame ([`phases`]): TumSim's ECI and ParSim's coincide with ECEF at t = 0 (ParSim's
//!   `initial.time_s` is 0, TumSim's start time), the Earth turns about +z at the same ω,
//!   and both evaluate the same planet and gravity (edl-core), the same atmosphere and wind
//!   (edl-atmos, a surface layer referred to `ground_altitude_m` in both).
//! - One body, one mass: `free_fall.body.mass_kg` is the mass of both phases; `descent_body`
//!   (ParSim's body: diameter, nose radius, drag table) gives the 3DOF drag, its own `mass_kg`
//!   is replaced (write the same value: a study dispersing the mass addresses
//!   `free_fall.body.mass_kg`).
//!
//! ## Case file
//! RON, starting `FlightCase(`; every struct denies unknown fields. Each field reuses the type
//! of the simulator it belongs to, with that type's units, defaults and ranges (edl-tumsim's
//! and edl-parsim's crate docs):
//!
//! | field | type | default | meaning |
//! |---|---|---|---|
//! | `name`, `description` | string | `""` | report name, provenance |
//! | `earth` | ParSim's [`edl_parsim::Earth`]: `Spherical`, `RotatingSphere`, `Wgs84` (at WGS-84's rotation rate only) | `Spherical` | both phases' planet; `Flat` is rejected (TumSim's flat frame is NED, ParSim's ENU) |
//! | `atmosphere`, `wind`, `wind_perturbation` | edl-atmos types | `Us76`, none, none | both phases |
//! | `launch_site` | ParSim's | the ground point below the release | north, east, drift are measured from it |
//! | `ground_altitude_m` | m | 0 | both phases' ground |
//! | `free_fall.body` | TumSim's `body` (mass, inertia) | required | |
//! | `free_fall.aero` | TumSim's `aero` | `None` | |
//! | `free_fall.initial` | TumSim's `initial` (at t = 0) | required | also ParSim's release point, heading and launch site default; longitude in ParSim's [−180, 360) |
//! | `free_fall.integrator` | TumSim's `integrator` | DOP853, 1e-10 | |
//! | `free_fall.output_step_s` | s | 0.1 | TumSim's `output.output_step_s` |
//! | `free_fall.bay_normal_body` | `(x, y, z)` body axes | `(-1, 0, 0)` (the base) | the bay's outward normal, length [0.001, 1000] |
//! | `free_fall.attitude_handoff` | TumSim's [`edl_tumsim::case::AttitudeHold`]: `(max_bay_flow_angle_deg:` (0, 180]`, hold_s:` [0, 1e4] (default 0)`, armed_below_altitude_m:` optional`)` | none | the attitude hand-off (above) |
//! | `descent_body` | ParSim's `body` | required | the body under the canopies |
//! | `stages` | ParSim's stages | required, ≥ 1 | the first one's trigger is the hand-off (above); a `MachBelow` or `DynamicPressureBelow` of it ends the free fall in TumSim's `stop.stop_mach_below` / `stop_dynamic_pressure_below_Pa` |
//! | `deployment_check` | `(max_bay_flow_angle_deg:` (0, 180]`, max_rate_deg_s:` (0, 1e5]`)`, both optional | none | pass/fail at the hand-off |
//! | `integration` | ParSim's `integration` | the paper's | the canopy phases; `max_time_s` bounds the whole flight |
//! | `budget` | `(max_steps:, max_wall_time_s:)` | 2 000 000, 120 s | the whole flight's |
//!
//! Validation ([`FlightCase::validate`], `edl check`) checks the flight's own rules, then the
//! two simulators' cases it builds; every error names the field by its path in the flight file
//! (`free_fall.body.inertia_kg_m2.ixx`, `descent_body.drag`, `stages[1].trigger`), so that the
//! message from a file has its line and column. ParSim's `mass_margin` and `ballistic` are not
//! flight fields.
//!
//! ## Outputs
//! One trajectory, the events and the summary ([`output`]); the hand-off report and the
//! deployment check ([`handoff`]). The summary's `warnings`: the flight's own before the run
//! ([`phases::case_warnings`], also what `edl check` prints), then ParSim's and TumSim's.
//!
//! ## Validation
//! `tests/continuity.rs` (the hand-off bit for bit), `tests/equivalence.rs` (a drag-only free
//! fall reproduces ParSim's 3-D run: landing 4.5e-4 m apart, events within 1.3e-7 s; bars 0.1 m
//! and 1e-3 s), `tests/stratos3.rs` (Stratos III against ParSim's α = 0 and α = 90 runs in the
//! same wind). The Stratos III comparison and why the flight follows the α = 0 run (the modelled
//! nose cone is statically stable nose first and settles so even after a tumbling release) are
//! in the crate's README.
//!
//! ## Errors
//! [`FlightError`]: the case ([`CaseError`]), either phase's run error, a landing before the
//! hand-off, no hand-off within `integration.max_time_s`.
#![warn(missing_docs)]

mod case;
mod error;
pub mod handoff;
pub mod output;
pub mod phases;
mod run;

pub use case::{BAY_FLOW_ANGLE, DeploymentCheck, FlightCase, FreeFall, RATE};
pub use error::{CaseError, FlightError};
pub use handoff::{DeploymentResult, Handoff};
pub use output::{FlightEvent, FlightOutput, FlightSummary, SIXDOF_COLUMNS};
pub use run::{run, run_in, run_shared};
