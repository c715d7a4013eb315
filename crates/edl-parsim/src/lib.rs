//! # edl-parsim: ParSim, 3DOF parachute descent
//!
//! ParSim is the conceptual-design descent simulator of the source paper ("Flight Simulations
//! of the Stratos III Parachute Recovery System", DARE, IAC 2018, section II), done properly and
//! in three dimensions: a point mass over the Earth models TumSim uses (the paper's spherical
//! non-rotating Earth, a rotating sphere, the rotating WGS-84 ellipsoid), in an atmosphere of
//! edl-atmos with wind, a body with C_D over Mach per angle of attack, any number of parachute
//! stages with triggers, opening-load models and envelopes, stagnation heating, the paper's 10 %
//! mass contingency as an option, and the landing point. One case is a RON file:
//!
//! ```
//! use edl_parsim::{ParSimCase, run};
//!
//! // 4 kg under a canopy of C_D·S = 0.8 × 1.5 m², open from release, over a flat Earth in
//! // uniform air: the descent settles at the terminal speed √(2 m g / (ρ Σ C_D·S)).
//! let case = ParSimCase::from_ron_str(
//!     r#"ParSimCase(
//!         earth: (model: Flat, flat_g_m_s2: 9.80665),
//!         atmosphere: Constant(density_kg_m3: 1.225, speed_of_sound_m_s: 340.294),
//!         initial: (altitude_m: 1000.0, speed_m_s: 0.0, flight_path_angle_deg: -90.0),
//!         body: (mass_kg: 4.0, diameter_m: 0.15, nose_radius_m: 0.05, drag: Constant(cd: 0.5)),
//!         stages: [(name: "main", area_m2: 1.5, cd0: 0.8,
//!                   trigger: TimeAfterRelease(time_s: 0.0), inflation: Instant)],
//!     )"#,
//!     "terminal.ron",
//! )?;
//! let out = run(&case)?;
//! let drag_area_m2 = 0.8 * 1.5 + 0.5 * std::f64::consts::PI * 0.075 * 0.075;
//! let terminal_m_s = (2.0 * 4.0 * 9.80665 / (1.225 * drag_area_m2)).sqrt(); // 7.279 m/s
//! let landing = &out.summary().landing;
//! assert!((landing.speed_m_s - terminal_m_s).abs() < 1e-5 * terminal_m_s); // default rtol 5e-5
//! println!("{}", out.print_report());
//! // the trajectory as CSV: a header line, then one row per output step and event
//! let mut csv = Vec::new();
//! out.write_trajectory_csv(&mut csv)?;
//! assert!(csv.starts_with(b"time_s,altitude_m,range_m,"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A case file is read with [`ParSimCase::from_path`] (its relative file paths against its
//! folder) and run with [`run_in`]; `edl run case.ron --out dir` writes the CSV files,
//! summary.json and plots.
//!
//! ## Model
//!
//! The paper's assumptions (section II), kept where it does not say otherwise: US76 (COESA) by
//! default; angle of attack constant per phase; C_D a function of Mach and α only; canopy drag
//! parallel to the free stream and added to the body's drag; the canopy's C_D constant during
//! inflation (only the area changes). Its 2-D trajectory, non-rotating sphere and still air are
//! now the special case `earth.model: Spherical` (the default), `wind: None` (the default)
//! of the 3-D model below; there is no second code path.
//!
//! ### Frames and state
//! State y = (r, v), 6 components: position and velocity in an Earth-centred inertial frame
//! (ECI) that coincides with the Earth-fixed frame (ECEF: z along the rotation axis, x through
//! longitude 0) at the release, t = `initial.time_s`; the Earth turns about +z at ω (0 for the
//! non-rotating models). The flat planet's frame is East-North-Up with its origin on the ground
//! at the launch site (or, without `launch_site`, below the release point). The geometry (height,
//! local North/East/Up frame, gravity, initial state, distances) is edl-core's
//! [`edl_core::planet`], shared with TumSim.
//!
//! ### Equations of motion
//! With g(r) the planet's gravitation, h(r) the height above the reference surface, n̂, ê, û the
//! local north, east and up unit vectors at r, and w = (w_n, w_e) the wind at h (relative to the
//! ground, where the air moves to):
//!
//! v_rel = v − ω ẑ × r,  v_air = v_rel − (w_n n̂ + w_e ê),
//!
//! r̈ = g(r) − (ρ(h)·|v_air|·C_DA(t, M)/(2m))·v_air,  M = |v_air|/a(h),
//! C_DA = C_D,body(M, α)·A_ref·[body drag on] + Σ_i C_D0,i·f_i(M)·S_0,i·a_i(t),
//!
//! where a_i(t) is stage i's drag-area fraction (0 before line stretch and after release, the
//! opening law while inflating, 1 open; [`opening`]). Every drag acts along −v_air; Mach,
//! dynamic pressure q = ½ρ|v_air|², the forces and the heat flux q̇ = k·√(ρ/r_n)·|v_air|³
//! (Sutton–Graves, k = 1.7415e-4 SI for Earth, edl-core) come from the airspeed. The wind terms
//! are skipped when the wind is calm and the rotation terms when ω = 0, so the paper's cases
//! cost what they cost in 2-D; the right-hand side allocates nothing and reads no file.
//!
//! ### Earth models (`earth.model`)
//! - `Spherical` (default, the paper's): a non-rotating sphere of radius `radius_m`, gravity
//!   −μ r/|r|³; height h = |r| − R (closed form).
//! - `RotatingSphere`: the same sphere turning at `rotation_rad_s` (default 7.292115e-5 rad/s,
//!   WGS-84).
//! - `Wgs84`: the WGS-84 ellipsoid turning at `rotation_rad_s`, gravitation `gravity`
//!   (edl-core's `GravityModel`, default J2 with the WGS-84 constants, as TumSim; `Wgs84Normal`
//!   and `PointMass(mu_m3_s2:)` too); altitudes are geodetic heights above the ellipsoid, from
//!   one Bowring step in the right-hand side (1e-8 m) and the converged routine in the outputs.
//! - `Flat`: flat ground, constant gravity `flat_g_m_s2` along −z, not rotating; latitude and
//!   longitude by the equirectangular mapping about the origin on a 6371 km sphere (as TumSim's
//!   flat Earth), within ±89° latitude.
//!
//! ### Initial state and the 2-D cases
//! `initial` gives the release point (geodetic latitude, longitude, altitude) and the velocity
//! *relative to the rotating Earth*: speed, flight-path angle above the local horizontal and
//! heading (azimuth clockwise from north); the inertial velocity adds ω ẑ × r. A 2-D case file
//! (no latitude, longitude or heading) is released at latitude 0, longitude 0, heading east, on
//! the non-rotating sphere in still air: its trajectory lies in the equatorial plane and every
//! figure is the 2-D one (tests/reproduces_2d.rs; measured against the 2-D implementation at
//! rtol = atol = 1e-12, nine cases: the figures within 1.9e-9 relative (1e-9 but for three
//! maxima of a `mass_margin` variant), event times within 2e-8 s, except what depends on the
//! step sequence, which rounding changes at such tolerances: the heat load (a quadrature on the
//! steps, within 1.8e-7 relative) and where the maxima lie (altitudes within 4.3e-7 relative,
//! times within 5.4e-5 s: a maximum's location is ill-conditioned); at the cases' own
//! tolerances, whose steps are mostly limited by the maximum step, within 1e-11 relative and
//! 1e-10 s, most figures bit for bit). Dopri5's tolerances
//! are `integration.rtol` and `atol` times √(4/6): its error norm is the root mean square over
//! the state's components, and this makes the norm of a planar 3-D state (two components zero)
//! the norm of the 2-D state, so that the paper's tolerances keep their meaning.
//!
//! ### Launch site, north/east, range
//! - The launch site is `launch_site` (latitude, longitude, height) or, without it, the ground
//!   point `initial.range_m` back from the release along the great circle of the initial heading
//!   (the 2-D meaning of `range_m`; giving both is rejected: they would say the same twice).
//! - `north_m`, `east_m`: azimuthal equidistant coordinates about the launch site, s·(cos α,
//!   sin α) with s the length of the geodesic from the site to the point's ground position
//!   (its latitude and longitude) and α its azimuth at the site: on the sphere the great circle
//!   (closed form, R·central angle); on WGS-84 the ellipsoid's geodesic by Vincenty's inverse
//!   method (0.5 mm), chosen over spherical formulas on a mean sphere (whose scale is off by up
//!   to 0.3 % in one direction); on the flat planet the plane coordinates. `drift_m` = s,
//!   `bearing_deg` = α in [0, 360).
//! - `range_m`: the downrange distance from the launch site along the great circle of the
//!   initial heading through the release point: the angle of the Earth-fixed position projected
//!   onto that great circle's plane, unwrapped over revolutions, times the sphere's radius (on
//!   WGS-84 the mean radius of curvature √(M N) at the release point); R·θ of the 2-D cases.
//! - Ground: the landing is where the height above the reference surface (the sphere, or the
//!   WGS-84 ellipsoid) falls through `ground_altitude_m`.
//!
//! ### Atmosphere and wind
//! One atmosphere type, edl-atmos's `AtmosphereModel`, loaded once before the run (a file
//! relative to the case file's folder with [`run_in`]); no file is read during the run. One
//! out-of-range policy for every model: the model must cover the release altitude and the
//! ground (checked by validation: US76 covers −5 km … 1000 km); a failure during the run between
//! them (a trajectory climbing out of a table, say) ends it with [`SimError::Atmosphere`]
//! naming the altitude; below the ground (only trial stages of the step that crosses it go
//! there) the air at the ground is used. The 2-D spellings `Constant(density_kg_m3:,
//! speed_of_sound_m_s:)` and `Model(<AtmosphereModel>)` are still read ([`AtmosphereSpelling`]);
//! `Us76` is no longer clamped (no 2-D case left its range). The wind is edl-atmos's
//! `WindProfile` with its `WindPerturbation`, loaded once as
//! `wind.load(base_dir, &wind_perturbation)?.with_ground(ground_altitude_m)`.
//!
//! ### Phases, events, integration
//! The run is integrated with edl-ode's Dopri5 (the paper's `ode45`) phase by phase. A phase
//! ends at the next event: a stage's trigger (altitude, Mach or dynamic pressure crossings are
//! event functions located to 1e-10 s on the dense output; time triggers end the phase
//! exactly), its line stretch (trigger + `delay_s`), the end of its inflation, the end of an
//! over-inflation, the release of a previous stage (at the next stage's line stretch), and the
//! ground (altitude falling through `ground_altitude_m`). The model switches configuration and
//! the integration restarts from the event state, so the right-hand side is never asked to be
//! smooth across an event. Defaults are the paper's: rtol 5e-5, atol 5e-8, maximum step 1 s,
//! and 1 % of the inflation (fill) time while a canopy inflates. The paper used `ode15s` for
//! the inflation phases; with the 1 % step limit the problem is not stiff and Dopri5 is used
//! throughout.
//!
//! Stages are armed in order: stage 0 at release, stage k when stage k − 1 is triggered.
//!
//! ### Maxima on the dense output
//! Speed, Mach, q, heat flux, deceleration, body drag, total force and every stage's load are
//! maximised over the continuous solution, not over the samples: every step's end value is a
//! candidate, and where a quantity's step-end samples rise and then fall (vₙ₋₁ < vₙ > vₙ₊₁)
//! a search on the two steps' interpolants between tₙ₋₁ and tₙ₊₁ (Brent's method: parabolic
//! steps from the three samples, golden-section safeguards) locates the interior maximum (to
//! 1e-7 of the bracket); at a phase's start and end the one-sided differences over 1e-6 of the
//! step give the direction the samples cannot. The heat load is integrated step by step with
//! the end-corrected trapezoidal rule h/2·(q̇₀ + q̇₁) + h²/12·(q̇₀' − q̇₁') (Euler–Maclaurin:
//! the integral of the cubic Hermite interpolant), the end slopes from the cubic through four
//! step-end samples (the one-sided differences at a phase's ends).
//!
//! ## Case file
//!
//! RON, starting `ParSimCase(`; every struct denies unknown fields; units are SI and in the
//! field names, angles in degrees in the file. `Option` fields may be written bare
//! (`area_m2: 0.2`) or as `Some(0.2)`; omitted fields take the defaults below. Examples:
//! `examples/stratos3_alpha0.ron`, `stratos3_alpha90.ron`, `aspire_sr01.ron`,
//! `drama_sphere.ron`, `supermax.ron`, `stratos2plus.ron`, `stratos3_reefed_main.ron` (reefing),
//! `stratos3_elastic.ron` (both canopies on elastic lines). The case round-trips losslessly
//! through `serde_json::Value`; a study overrides fields by path on that value, e.g.
//! `body.mass_kg`, `stages[0].area_m2`, `stages[0].trigger.AltitudeBelow.altitude_m`
//! (externally tagged enums add the variant name to the JSON path), `initial.altitude_m`.
//!
//! ### Top level ([`ParSimCase`])
//! Every number has a finite allowed range (DESIGN.md §5), generous for any planet from Ceres
//! to Jupiter and any body from a gram to a thousand tonnes; a value outside it, NaN or
//! infinity is rejected by validation (`edl check` and `edl run` alike) with the field, the
//! value and the range. Ranges are written `[a, b]` (ends included) or `(a, b]` (`a` excluded).
//!
//! | field | type, unit | default | allowed | meaning |
//! |---|---|---|---|---|
//! | `name` | string | `""` | | report name |
//! | `description` | string | `""` | | provenance, assumptions |
//! | `earth` | [`Earth`] | spherical | below | planet |
//! | `atmosphere` | an edl-atmos `AtmosphereModel`: `Us76` \| `Constant(density_kg_m3:, speed_of_sound_m_s:)` \| `Exponential(..)` \| `Table(path:)` \| `Sounding(path:, format:, blending_height_m:)` (a sounding below its top, blended into US76 above over `blending_height_m`, [100, 1e5] m, default 10 000); also `Model(<AtmosphereModel>)` | `Us76` | the model's own; it must cover `initial.altitude_m` and `ground_altitude_m` (a sounding: from its lowest level up) | loaded before the run, files relative to the case file's folder with [`run_in`] (the working directory with [`run`]) |
//! | `wind` | edl-atmos `WindProfile`: `None` \| `Constant(north_m_s:, east_m_s:)` \| `ConstantFrom(speed_m_s:, from_deg:)` \| `Table(altitude_m:, north_m_s:, east_m_s:, surface_layer:)` \| `TableFrom(altitude_m:, speed_m_s:, from_deg:, surface_layer:)` \| `Sounding(path:, format:, surface_layer:)` (UWyo TEXT:LIST or CSV) | `None` | components [−1000, 1000] m/s, speeds [0, 1000] m/s, directions from [0, 360) deg clockwise from north, altitudes [−20 000, 1e7] m strictly increasing; `surface_layer`: `PowerLaw(exponent:)` [0, 1] or `LogLaw(roughness_length_m:)` [1e-5, 10] m, referred to `ground_altitude_m`; a sounding file is read by `edl check` ([`edl_atmos::wind`], [`edl_atmos::sounding`]) | wind relative to the ground, where the air moves to; interpolated in components |
//! | `wind_perturbation` | `(speed_factor:, rotation_deg:)` | `(1, 0)` | [0, 100], [−360, 360] deg | factor on the speed, rotation clockwise from north |
//! | `initial` | [`Initial`] | required | below | state at release |
//! | `launch_site` | `Some((latitude_deg:, longitude_deg:, altitude_m:))` | the point `range_m` back along the heading | [−90, 90] deg, [−180, 360) deg, [−20 000, 100 000] m (default 0); ±89° with `Flat`; not with a non-zero `initial.range_m` | drift is measured from it |
//! | `body` | [`Body`] | required | below | the descending body |
//! | `stages` | list of [`Stage`] | `[]` | at most 100 | canopies in deployment order |
//! | `ballistic` | bool | `false` | | allows an empty `stages` (a free fall) |
//! | `ground_altitude_m` | m above the reference surface (sphere or WGS-84 ellipsoid) | 0 | [−20 000, 100 000], inside the atmosphere (≥ −5000 with `Us76`) | landing altitude |
//! | `mass_margin` | fraction | none | [0, 0.9], and (1 ± m)·mass in `body.mass_kg`'s range | also runs (1 ± m)·mass (the paper's 0.1) |
//! | `integration` | [`Integration`] | paper's | below | tolerances, steps, output |
//! | `budget` | `(max_steps:, max_wall_time_s:)` | 2 000 000 steps, 120 s | [1, 1e9] steps, [0.001, 86 400] s | work budget of the run ([`edl_core::budget`]) |
//!
//! `earth`:
//!
//! | field | unit | default | allowed |
//! |---|---|---|---|
//! | `model` | `Spherical` \| `RotatingSphere` \| `Wgs84` \| `Flat` | `Spherical` | |
//! | `radius_m` | m | 6 371 000 | [1e5, 1e8] (the spheres) |
//! | `mu_m3_s2` | m³/s² | 3.986004418e14 | [1e9, 1e18] (the spheres) |
//! | `flat_g_m_s2` | m/s² | 9.80665 | [0.01, 100] (`Flat` only) |
//! | `rotation_rad_s` | rad/s | 7.292115e-5 | [−1e-3, 1e-3] (`RotatingSphere`, `Wgs84`) |
//! | `gravity` | `J2(mu_m3_s2:, j2:, radius_m:)` \| `PointMass(mu_m3_s2:)` \| `Wgs84Normal` | J2, WGS-84 constants | μ [1e9, 1e18] m³/s², J2 [−0.1, 0.1], radius [1e5, 1e8] m (`Wgs84` only) |
//!
//! `atmosphere`: `Constant(density_kg_m3:` [0, 1000] kg/m³`, speed_of_sound_m_s:` [1, 10 000]
//! m/s`)`; `Exponential((surface_density_kg_m3:` [1e-9, 1000]`, scale_height_m:` [100,
//! 1e6]`, temperature_k:` [1, 10 000]`, molar_mass_kg_mol:` [0.001, 1]`))`; an error of a
//! parameter names `atmosphere.<parameter>` (`wind.<field>` for the wind); a file's content
//! error keeps the file and its line.
//!
//! `initial`:
//!
//! | field | unit | default | allowed |
//! |---|---|---|---|
//! | `altitude_m` | m | required | [−20 000, 1e7], at least 0.001 m above `ground_altitude_m`, inside the atmosphere (≤ 1e6 with `Us76`) |
//! | `range_m` | m | 0 | [−1e9, 1e9]; 0 with `launch_site` |
//! | `speed_m_s` | m/s, relative to the rotating Earth | required | [0, 30 000] (0: a drop from rest) |
//! | `flight_path_angle_deg` | deg | 0 | [−90, 90], above the local horizontal |
//! | `time_s` | s | 0 | [−1e6, 1e6] |
//! | `latitude_deg` | deg, geodetic | 0 | [−90, 90] (±89 with `Flat`) |
//! | `longitude_deg` | deg | 0 | [−180, 360) |
//! | `heading_deg` | deg, azimuth of the Earth-relative velocity, clockwise from north | 90 (east) | [0, 360) |
//!
//! `integration`:
//!
//! | field | unit | default | allowed |
//! |---|---|---|---|
//! | `rtol` | – | 5e-5 | [1e-14, 0.1] |
//! | `atol` | – | 5e-8 | [1e-14, 10] |
//! | `max_step_free_fall_s` | s | 1.0 | [1e-4, 1e4] |
//! | `max_step_inflation_fraction` | of the inflation/fill/over-inflation time | 0.01 | [1e-4, 1] |
//! | `output_step_s` | s | 0.1 | [1e-4, 1e4], and ≥ `max_time_s` / 2e6 |
//! | `max_time_s` | s after release | 36 000 | [0.001, 1e6] |
//!
//! The trajectory has a row every `output_step_s` and at every event; its size budget is 2e6
//! rows over `max_time_s` ([`MAX_OUTPUT_GRID_ROWS`]) (checked before the run: a finer output needs a shorter
//! `max_time_s`). A run that has not landed by `max_time_s` is [`SimError::NoLanding`] with the
//! state reached.
//!
//! ### Body ([`Body`])
//!
//! | field | unit | default | allowed |
//! |---|---|---|---|
//! | `mass_kg` | kg | required | [0.001, 1e6] |
//! | `diameter_m` | m | required | [0.001, 100] |
//! | `reference_area_m2` | m² | π d²/4 | [1e-6, 1e4] |
//! | `nose_radius_m` | m (for the heat flux) | required | [1e-4, 100] |
//! | `alpha_deg` | deg, free-fall angle of attack | 0 | [0, 180] |
//! | `drag_under_canopy` | bool | `true` | |
//! | `drag` | see below | required | C_D values [0, 100], Mach breakpoints [0, 200], angles [0, 180] deg |
//!
//! `drag_under_canopy`: `true` keeps the body's drag on under the canopies, as in the paper;
//! `false` switches it off from the first line stretch. `drag` is one of:
//!
//! - `Constant(cd: 0.5)`;
//! - `Mach(cd_over_mach: (x: [Mach..], y: [C_D..]))`;
//! - `PerAlpha(tables: [(alpha_deg: 0.0, cd_over_mach: (x: [..], y: [..])), ..])` — one table
//!   per angle; every angle the case uses (`body.alpha_deg`, `stages[].body_alpha_after_deg`)
//!   must be listed (no interpolation across angles);
//! - `MachAlpha(cd_mach_alpha_deg: (x: [Mach..], y: [alpha_deg..], z: [..]))` — bilinear,
//!   row-major in Mach.
//!
//! Tables are edl-core's: linear, end values held, strictly increasing breakpoints (checked
//! when the file is read), values in the ranges above.
//!
//! ### Stage ([`Stage`])
//! | field | unit | default | allowed | meaning |
//! |---|---|---|---|---|
//! | `name` | | required | non-empty, unique | names the column `force_<name>_N` (quoted in the CSV files where it needs to be) |
//! | `area_m2` or `nominal_diameter_m` | m², m | one required | [1e-4, 1e4] m², [0.01, 200] m | S0 (S0 = π D0²/4) |
//! | `cd0` | – | required | [0.001, 10] | C_D at M = 0 on S0 |
//! | `cd_mach_factor` | table | none | Mach [0, 200], factor [0, 100] | C_D(M) = cd0·f(M) |
//! | `trigger` | [`Trigger`] | required | below | when the stage is deployed |
//! | `delay_s` | s | 0 | [0, 1e4] | trigger → line stretch (no drag meanwhile) |
//! | `inflation` | [`Inflation`] | required | below | opening model: from line stretch to the full drag area, or to the first reefed area |
//! | `reefing` | list of [`ReefingStep`] | `[]` | at most 8; below | reefed drag areas and their disreefs ([`reefing`]) |
//! | `line_length_m` | m | none | [0.01, 1000] | the unstretched length of elastic lines; else reported only (the paper's model has no line-stretch dynamics) |
//! | `deployment` | [`deployment::Deployment`] | none (instantaneous line stretch) | below | pack ejection, line stretch and the loads on elastic lines ([`deployment`]) |
//! | `release_previous` | bool | `false` | not on the first stage | the previous stage is cut away at this stage's line stretch |
//! | `body_alpha_after_deg` | deg | unchanged | [0, 180] | body angle of attack from this line stretch on |
//! | `envelope` | [`Envelope`] | no checks | `max_force_N` [0.001, 1e9] N; `dynamic_pressure_Pa: (min:` [0, 1e8]`, max:` (0, 1e8]`)` Pa; `mach: (min:` [0, 200]`, max:` (0, 200]`)`; min ≤ max | limits checked at deployment and over the opening |
//!
//! Triggers ([`Trigger`]): `AltitudeBelow(altitude_m:)` ([−20 000, 1e7] m, above the ground;
//! falling through; at once if armed below), `TimeAfterRelease(time_s:)` ([0, 1e6] s, before
//! `max_time_s`; after `initial.time_s`; at once if armed later), `TimeAfterPrevious(time_s:)`
//! (the same range; after the previous stage's trigger), `MachBelow(mach:)` ((0, 200]) and
//! `DynamicPressureBelow(dynamic_pressure_Pa:)` ((0, 1e8] Pa) (a downward crossing after
//! arming: "after the peak"), `FirstOf(triggers: [..])` (at least one). A barometric altimeter
//! ([`sensor`]: noise, first-order lag, sample rate, sampled from arming) fires
//! `BarometricBelow(altitude_m:, sensor:)` (the altitude as `AltitudeBelow`) at its first
//! filtered reading at or below the altitude, and `AfterApogee(delay_s:, sensor:)` (the delay as
//! `time_s`) that long after its first reading below the previous one; `sensor: (noise_m:` [0,
//! 1e4] m, default 0`, lag_s:` [0, 1000] s, default 0`, sample_rate_hz:` (0, 1e4] Hz, default
//! 100, and at most 1e8 samples over `max_time_s``, seed:` any u64, default 0`)`; the summary
//! gives the filtered reading that fired as `stages[i].trigger_sensor_altitude_m`. A trigger
//! that can never fire (an altitude at or below the ground, a time at or beyond `max_time_s`, an
//! empty `FirstOf`) is a validation error; a trigger above the initial altitude is allowed (it
//! fires when armed).
//!
//! Inflation ([`Inflation`]; equations in [`opening`]): `Instant`;
//! `Paper(inflation_time_s:` [0.001, 1000] s`, shock_load_factor:` [1, 10]`)`;
//! `FillTime(fill_time_s:` [0.001, 1000] s ` | fill_constant:` [0.1, 1000]`, exponent:` [0.1,
//! 10], default 1`, overinflation: (factor:` [1, 10]`, decay_time_s:` [0.001, 1000] s`))`. A
//! first stage with `fill_constant` that reaches line stretch at release from rest (speed 0, no
//! delay, a trigger true at release) is rejected: its fill time n·D0/V is undefined.
//!
//! Reefing ([`ReefingStep`]; semantics in [`reefing`], equations in [`opening`]): `reefing:
//! [(drag_area_fraction:` (0, 1), strictly increasing over the steps`, disreef:
//! TimeAfterLineStretch(time_s:` (0, 1e4] s, increasing over consecutive time triggers`) |
//! AltitudeBelow(altitude_m:` [−20 000, 1e7] m, above the ground, decreasing over consecutive
//! altitude triggers`), inflation:` an [`Inflation`] with its ranges`), ..]`. The stage's
//! `inflation` opens the canopy from line stretch to the first step's drag area; each step's
//! `inflation` is the transition its disreef starts, from the drag area reached (continuous,
//! but for `Instant`) to the next step's, after the last step to the full drag area. Example:
//! `examples/stratos3_reefed_main.ron`.
//!
//! Deployment on elastic lines ([`deployment::Deployment`]; sequence and line law in
//! [`deployment`]): `deployment: Some((canopy_mass_kg:` [0, 1e4] kg, with half of `line_mass_kg`
//! (default 0, [0, 1e4] kg) more than 0 and at most 0.9 of the lightest body mass`, ejection:`
//! none (line stretch at trigger + `delay_s`, lines taut) `| Some((speed_m_s:` (0, 1000] m/s`,
//! pack_drag_area_m2:` [0, 1000] m², default 0`)), lines: (stiffness: Axial(ea_over_l_N_m:` [1,
//! 1e12] N/m`) | FromLines(count:` [1, 1e4]`, rated_strength_N:` (0, 1e8] N`,
//! elongation_at_rated:` (0, 1), k = n·F_r/(ε_r·L) in [1, 1e12] N/m`), damping_ratio:` [0, 0.99],
//! default 0`), added_mass_coefficient:` none or [0, 10]`, rigid_after_s:` [0, 1e4] s, default
//! 2`))`; `line_length_m` is then required. The canopy and the body fly as two masses from the
//! ejection (or line stretch) to `rigid_after_s` after the stage's full open (integrated by
//! Bdf), the reported load is the line tension, and the summary adds the stage's
//! `snatch_force` and `inflation_peak_force`. Example: `examples/stratos3_elastic.ron`.
//!
//! Envelope checks: the q and Mach ranges at line stretch, the maximum against the stage's
//! peak reported load (and, for a reefed stage, against each transition's peak); each with pass/fail and a margin (1 − value/limit for the force; the
//! relative distance to the nearer bound for ranges; negative when failing). A stage that never
//! deploys fails its envelope.
//!
//! ### Errors
//! [`ParSimCase::from_ron_str`] / [`ParSimCase::from_path`] parse *and validate*. Every error
//! names the file, line, column and field path: parse errors (syntax, unknown fields — also
//! inside enum variants such as `Paper(..)` —, missing fields, a non-monotonic table) from
//! RON's span, validation errors ([`CaseError::Invalid`], with the value in at most 6
//! significant digits and the allowed range: ``field `earth.radius_m` = 1e-300: must lie in
//! [100000, 1e8] m``) located by finding the field in the text. [`ParSimCase::validate`] alone
//! (for a case built or overridden in code) names the field path and value. Rejected besides
//! the ranges above: a never-firing trigger; an empty stage list without `ballistic: true`; a
//! body angle without a drag table; duplicate stage names; `release_previous` on the first
//! stage; an initial state at or below the ground; an output grid over its size budget;
//! `initial.range_m` with `launch_site`. [`ParSimCase::validate_in`] also reads the atmosphere's
//! and the wind's files; a run reads them before it starts, and a missing or bad one is the
//! same input error ([`SimError::Case`]: `atmosphere.path`, `wind.path`, or the file and line).
//!
//! ## Outputs ([`RunOutput`])
//! - Trajectory (`trajectory_columns`, `series`, `write_trajectory_csv`): a row every
//!   `output_step_s` and at every event (the row at an event has the configuration after it),
//!   columns `time_s, altitude_m, range_m, speed_m_s, horizontal_speed_m_s,
//!   vertical_speed_m_s, flight_path_angle_deg, mach, dynamic_pressure_Pa, density_kg_m3,
//!   body_drag_N, force_<stage>_N…, total_force_N, deceleration_g, heat_flux_W_m2,
//!   latitude_deg, longitude_deg, north_m, east_m, ground_speed_m_s, airspeed_m_s, heading_deg,
//!   wind_north_m_s, wind_east_m_s, phase` (with a stage on elastic lines `line_tension_N,
//!   line_strain, canopy_altitude_m, canopy_speed_m_s, canopy_vertical_speed_m_s` before
//!   `phase`: [`deployment`]). Speeds are Earth-relative (`speed_m_s` its
//!   magnitude, `horizontal_speed_m_s` = `ground_speed_m_s` its horizontal part, vertical
//!   positive up; the flight-path angle atan2(vertical, horizontal)); `heading_deg` is the
//!   course over ground in [0, 360) (0 at zero ground speed); `airspeed_m_s` = |v_air|;
//!   `wind_*` the wind at the point; latitude, longitude (in (−180, 180]), north and east as
//!   above.
//!   `force_<stage>_N` is the stage's *reported* load (for the `paper` model, with the C_k
//!   triangle); `total_force_N` = body drag + Σ reported loads; `deceleration_g` =
//!   total_force_N/(m·g0); `phase` is `free_fall`, `<stage>_deploying`, `<stage>_inflating`,
//!   `<stage>_reefed`, `<stage>_disreefing`, `<stage>_overinflated`, `<stage>_open` (the
//!   latest stage), or `landed`. The columns are
//!   derived from the recorded states when first asked for.
//! - Events (`events`, `write_events_csv`): `release`, `trigger`, `ejection`, `line_stretch`,
//!   `reefed_open`, `disreef`, `full_open`, `overinflation_end`, `lines_rigid`, `released`,
//!   `landing`, with the full state, the airspeed, the place
//!   (latitude, longitude, north, east) and the ECI state vector (x, y, z, v_x, v_y, v_z).
//! - [`Summary`] (`summary.json`): `initial`, `landing.{time_s, speed_m_s, range_m,
//!   airspeed_m_s, latitude_deg, longitude_deg, north_m, east_m, drift_m, bearing_deg, ..}`
//!   (every `StateAt` — `deploy`, `line_stretch`, `full_open` — also has `latitude_deg`,
//!   `longitude_deg`, `north_m`, `east_m`),
//!   `max_speed.{speed_m_s, time_s, altitude_m}`, `max_mach`, `max_dynamic_pressure_Pa`,
//!   `max_heat_flux_W_m2`, `heat_load_J_m2`, `max_deceleration_g` (each `*_at` with time and
//!   altitude), `stages[]` in deployment order with `name`, `deploy.{time_s, altitude_m,
//!   speed_m_s, mach, dynamic_pressure_Pa, ..}` (at the trigger), `line_stretch`, `full_open`,
//!   `peak_force.{force_N, time_s, altitude_m}`, for a reefed stage `peaks[]` (one per
//!   transition reached: `name` `opening`, `disreef_1`, …, `start_time_s`,
//!   `inflation_time_s`, `force_N`, `time_s`, `altitude_m`, `max_force` against the envelope;
//!   `peak_force` is the largest; study metrics `stages[main].peaks[disreef_1].force_N`),
//!   `steady_force_at_full_open_n`, on elastic lines `snatch_force` and
//!   `inflation_peak_force` (`{force_N, time_s, altitude_m}`: the first tension maximum after
//!   line stretch, the largest later one while elastic) and `lines_rigid_time_s`,
//!   `envelope.{pass, max_force, dynamic_pressure, mach}`; `envelope_pass`, `stats` (steps,
//!   right-hand sides, phases, and of the phases on elastic lines `elastic_steps`,
//!   `jacobian_evaluations`, `lu_decompositions`), and
//!   `mass_variants[]` (mass factor, mass, full summary) with `mass_margin`.
//!
//! ## Validation (tests/validation.rs; printed with `--nocapture`)
//!
//! | check | edl | reference | bar |
//! |---|---|---|---|
//! | ASPIRE SR01 deployment altitude | 42 377.5 m | flight 42 430 m (−0.12 %) | 0.5 % |
//! | ASPIRE SR01 deployment Mach | 1.7671 | flight 1.77 (−0.17 %) | 1 % |
//! | ASPIRE `paper` peak load | 153.97 kN | paper's ParSim 146.59 kN (**+5.0 %**); flight 144.07 kN (+6.9 %) | issue: 3 % — not met, see below |
//! | ASPIRE `fill-time` j = 1 / j = 2 (t_f = 0.5 s) | 118.4 / 122.0 kN | flight 144.07 kN (−17.8 % / −15.3 %) | printed |
//! | ASPIRE `fill-time` j = 1, C_x = 1.3 over 0.2 s | 149.9 kN | flight (+4.1 %) | printed |
//! | Stratos III α = 0 landing speed | 13.62 m/s | paper ≈ 14 | ± 0.7 |
//! | Stratos III α = 0 under the drogue before the main | 58.81 m/s | paper 58 | ± 4 |
//! | Stratos III α = 0 envelope | all 6 checks pass | paper: pass | pass |
//! | Stratos III α = 90 drogue deployment speed / before the main / landing | 50.3 / 58.8 / 13.62 m/s | paper 50 / 59 / ≈ 14 | printed, asserted ± 4 / ± 4 / ± 0.7 |
//! | Stratos III α = 90 maximum speed | 973 m/s at 104 s | paper 958 m/s at ≈ 100 s | 5 % |
//! | Kepler orbit (DRAMA state, no drag, rtol 1e-11) | range, time | closed form: 1.7e-14, 1.7e-14 | 1e-6 |
//! | drop in constant ρ and g, v_t·tanh(g t/v_t) | worst 2.2e-6 (default), 8.3e-10 (tight) | closed form | 2e-5 / 1e-8 |
//! | steady descent √(2mg/(ρ C_D S)) | < 1e-12 | closed form | 0.1 % |
//! | reefed steps 0.2, 0.5 and full of C_D S0 held 60 s: √(2mg/(ρ f C_D S0)) (tests/reefing.rs) | 2.2e-16, 0, 2.9e-5 | closed form | 0.1 % |
//! | event times, tight (1e-11) vs default tolerance, all six examples | worst 6.0e-4 s | | 0.01 s |
//! | snatch on elastic lines, ΔV = 10 m/s, k = 1e4 N/m, μ = 0.9 kg: ΔV·√(kμ) (tests/elastic_lines.rs) | −4.4e-10; time of the peak π/2·√(μ/k): 2.0e-7 | closed form | 0.1 % |
//! | undamped snatch: rebound at −ΔV; energy over the flight | 1.4e-9 m/s; 1.3e-11 | closed form, conservation | 1e-5 m/s, 1e-7 |
//! | snatch with the added mass (k_a = 1, m_a = 0.903 kg): ΔV·√(kμ') | +7.3e-4 (the canopy's small drag) | closed form | 0.5 % |
//! | damped taut line ζ = 0.05: logarithmic decrement 2πζ/√(1 − ζ²) | +1.6e-3 … +1.8e-3 (air's damping 0.2 %) | closed form | 1 % |
//! | mortar ejection: body recoil m_c/m·ΔV | < 1e-15 m/s | momentum | 1e-12 |
//! | stiff lines k = 1e5 … 1e7 N/m against the rigid model (C_k = 1): main peak, its time, landing | ≤ 3.7e-4, ≤ 0.4 ms, ≤ 7e-4 s | rigid limit (D·m_b − F·m_c)/m | 1e-3, 1 ms, 1e-3 s |
//!
//! **The `paper` reading and ASPIRE.** No reading of the paper's text that keeps its linear
//! inflation reproduces its ASPIRE figure within the issue's 3 %: the readings tried (table in
//! [`opening`]) give 118, 154 (two of them) and 162 kN with the linear area, 151 and 149 kN
//! only when the canopy is given its full area at line stretch. edl's reading is +5.0 % on
//! ASPIRE and −4.5 % on the Stratos III main; the residuals have opposite signs for the heavy
//! ASPIRE payload (little speed lost while inflating) and the light nose cone (much speed
//! lost), so no single deceleration or C_k convention removes both, and the paper's exact
//! post-processing cannot be recovered from its text. The test asserts the measured +5.0 %
//! so that a regression shows.
//!
//! ### Stratos III: edl against the paper's other section V figures
//! | figure | edl α = 0 | paper α = 0 | edl α = 90 | paper α = 90 |
//! |---|---|---|---|---|
//! | maximum speed | 1099 m/s at 116 s (36.3 km) | ≈ 1190 m/s at ≈ 140 s | 973 m/s at 104 s | 958 m/s at ≈ 100 s |
//! | drogue deployment (4000 m) | 203.1 s, 132 m/s, q 7.2 kPa | 156 s | 368.7 s, 50.3 m/s | 415 s, 50 m/s |
//! | drogue peak load | 0.81 kN | 2.5 kN (+ 1 kN body) | 0.13 kN | "reduced drastically" |
//! | main deployment (1000 m) | 247.7 s, 58.8 m/s | ≈ 193 s, 58 m/s | 416.9 s, 58.8 m/s | 460 s, 59 m/s |
//! | main peak load | 3.15 kN | 3.3 kN | 3.15 kN | same as α = 0 |
//! | landing | 317.7 s, 13.62 m/s | ≈ 250 s, ≈ 14 m/s | 486.9 s, 13.62 m/s | 530 s, ≈ 14 m/s |
//!
//! Why they differ (not tuned away):
//! - **The body's drag table.** The paper does not publish its nose-cone C_D; edl's examples
//!   use the a-priori estimate of `refdata/stratos3` (C_D 0.40 … 0.90 on π d²/4). With it the
//!   16 kg body (m/(C_D A) ≈ 290 … 660 kg/m²) reaches its maximum speed high up (36 km), where
//!   drag first balances gravity, and then descends near its terminal speed (132 m/s at 4 km).
//!   The paper's figures imply a much lower drag above ≈ 10 km: a drag-free fall from 100 km
//!   reaches 4 km after 141.8 s at 1404 m/s (edl, C_D = 0); the paper's 1190 m/s at 140 s and the drogue at
//!   156 s are close to that, and its drogue load (2.5 kN ≈ C_k·q·C_D S with q ≈ 21 kPa, i.e.
//!   ≈ 230 m/s at 4 km) and its "1 kN still generated by the body" both need a body much
//!   faster at 4 km than any C_D ≈ 0.4 table allows. The drogue deployment time, the drogue
//!   load, the main deployment time and the landing time all follow from this.
//! - **What agrees, and why.** Quantities set by the canopies rather than the body — the speed
//!   under the drogue (58.8 vs 58 m/s), the landing speed (13.6 vs 14 m/s), the main's load
//!   (3.15 vs 3.3 kN, the opening-model reading above) — agree, and so does the 90° case's
//!   maximum speed (973 vs 958 m/s) and drogue deployment speed (50.3 vs 50 m/s), where the
//!   broadside table evidently resembles the paper's. The 90° case's drogue comes 46 s earlier than the
//!   paper's although the speed at 4 km matches: the difference accumulates higher up, where
//!   the assumed broadside table and the paper's unpublished one evidently differ at
//!   transonic and supersonic Mach.
//! - The DRAMA sphere (example `drama_sphere.ron`, mass assumed) gives 1758 km, 166 m/s,
//!   364 s against Table 1's DRAMA 2202 km, 159 m/s, 462 s and ParSim 2119 km, 155 m/s,
//!   451 s. No mass reproduces the three figures together from the stated initial state
//!   (edl runs: 60 kg → 1039 km, 480 s, 50 m/s; 100 kg → 1203 km, 431 s, 65 m/s; 2000 kg →
//!   2070 km, 361 s, 335 m/s; the drag-free Kepler arc lands after 359 s), so the paper's runs
//!   must have used a different initial state or model (for example DRAMA's 7.39 km/s relative
//!   to the rotating Earth); edl reports the difference rather than fitting it.
//!
//! ## Speed
//! One Stratos III α = 0 run with its summary (538 steps, 3234 right-hand sides) took 0.39 ms
//! of CPU time in the 2-D implementation (benches/benches/parsim.rs, benches/README.md).
//! Timed in a loop of `run_summary_in` on a shared 2-core machine (best of 5 × 1000 runs, load
//! average about 1.2), beside the 2-D code's 0.356 ms: 0.42 ms; Stratos III in the El
//! Arenosillo sounding on the non-rotating sphere 0.50 ms, on the rotating WGS-84 Earth with
//! J2 0.65 ms (examples/stratos3_wind.ron); callgrind counts 10 % fewer instructions than the
//! first 3-D version on each. What keeps it there: the wind terms are skipped in calm air and
//! the rotation terms at ω = 0; the sphere's height and gravity share |r|; US76 and a uniform
//! atmosphere are evaluated directly, US76 for density and speed of sound only; the wind
//! table's interval is searched from the previous one; the step end's air and (off the
//! sphere) height are those of the integrator's last stage, computed once; the downrange angle
//! (an atan2) is computed per tenth of the in-plane radius travelled rather than per step
//! (see the recorder module, `src/recorder.rs`); the hot path allocates nothing per step;
//! the trajectory columns (place, projection) are derived only when read.
#![warn(missing_docs)]

use std::path::Path;

mod case;
pub mod deployment;
mod elastic;
mod error;
mod events;
mod floor;
mod geometry;
mod max_search;
mod model;
pub mod opening;
mod output;
mod phase;
mod phase_system;
mod recorder;
pub mod reefing;
pub mod sensor;
mod sim;
mod stages;
mod validate;
mod warnings;

pub use case::{
    AlphaTable, AtmosphereSpelling, BaroSensor, Body, BodyDrag, DEFAULT_EARTH_MU_M3_S2,
    DEFAULT_EARTH_RADIUS_M, DEFAULT_FLAT_G_M_S2, Earth, EarthModel, Envelope, Inflation, Initial,
    Integration, LaunchSite, Overinflation, ParSimCase, Range, Stage, Trigger,
};
pub use error::{CaseError, Location, SimError, StateReached};
pub use floor::RhsFloor;
pub use geometry::{GroundPlace, InertialState};
pub use output::{
    At, EnvelopeResult, Event, InitialSummary, Landing, LimitCheck, MAX_OUTPUT_GRID_ROWS,
    MAX_STAGES, MAX_TRAJECTORY_SAMPLES, MassVariant, MaxSpeed, OpeningPeak, PeakForce, RangeCheck,
    RunOutput, RunStats, StageSummary, StateAt, Summary,
};
pub use reefing::{Disreef, MAX_REEFING_STEPS, ReefingStep};
pub use warnings::case_warnings;

/// Validates and runs a case: the nominal mass, and with `mass_margin` also (1 ± margin)·mass
/// (their summaries in [`Summary::mass_variants`]; the trajectory is the nominal one).
/// A `Model(Table(path:))` sounding is read relative to the working directory; see [`run_in`].
///
/// ```
/// use edl_parsim::{ParSimCase, run};
///
/// // 16 kg dropped from 3 km; the main opens (instantly) as the body falls through 2.5 km.
/// let mut case = ParSimCase::from_ron_str(
///     r#"ParSimCase(
///         earth: (model: Flat, flat_g_m_s2: 9.80665),
///         atmosphere: Constant(density_kg_m3: 1.1, speed_of_sound_m_s: 340.0),
///         initial: (altitude_m: 3000.0, speed_m_s: 0.0, flight_path_angle_deg: -90.0),
///         body: (mass_kg: 16.0, diameter_m: 0.278, nose_radius_m: 0.1, drag: Constant(cd: 0.4)),
///         stages: [(name: "main", area_m2: 2.0, cd0: 0.65,
///                   trigger: AltitudeBelow(altitude_m: 2500.0), inflation: Instant)],
///     )"#,
///     "drop.ron",
/// )?;
/// case.mass_margin = Some(0.1); // also fly 14.4 kg and 17.6 kg
/// let out = run(&case)?;
/// let summary = out.summary();
/// let deploy = summary.stages[0].deploy.ok_or("the main did not deploy")?;
/// assert!((deploy.altitude_m - 2500.0).abs() < 1e-6); // the trigger, found on the dense output
/// let [light, heavy] = &summary.mass_variants[..] else {
///     return Err("two mass variants expected".into());
/// };
/// assert!((light.mass_kg - 14.4).abs() < 1e-12 && (heavy.mass_kg - 17.6).abs() < 1e-12);
/// // under the canopy the descent speed grows with √m
/// assert!(light.summary.landing.speed_m_s < summary.landing.speed_m_s);
/// assert!(summary.landing.speed_m_s < heavy.summary.landing.speed_m_s);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(case: &ParSimCase) -> Result<RunOutput, SimError> {
    run_in(case, None)
}

/// [`run`] with a relative sounding-file path in the case resolved against `base_dir` (the
/// case file's folder).
pub fn run_in(case: &ParSimCase, base_dir: Option<&Path>) -> Result<RunOutput, SimError> {
    let files = &mut edl_atmos::SoundingFiles::new();
    output_of(case, run_with(case, base_dir, files, true, None)?)
}

/// [`run_in`] from `start`, a time and ECI state after release, instead of `initial`'s speed,
/// flight-path angle and heading (`initial` still places the release point, the launch site
/// and the downrange, and `initial.time_s` is still the release time: geometry module docs):
/// the entry point of edl-flight's hand-off. `start` is used bit for bit; it must be finite,
/// at or after `initial.time_s` and before `initial.time_s + integration.max_time_s`
/// ([`CaseError::Invalid`] of `start.time_s` or `start.state` otherwise). Sounding files are
/// read through `soundings` (shared with other runs).
pub fn run_from_state(
    case: &ParSimCase,
    start: &InertialState,
    base_dir: Option<&Path>,
    soundings: &edl_atmos::SoundingCache,
) -> Result<RunOutput, SimError> {
    let t0 = case.initial.time_s;
    let t = start.time_s;
    if !(t >= t0 && t < t0 + case.integration.max_time_s) {
        let reason = "must lie in [initial.time_s, initial.time_s + integration.max_time_s) s";
        return Err(CaseError::invalid("start.time_s", t, reason).into());
    }
    if let Some(x) = start
        .position_m
        .iter()
        .chain(&start.velocity_m_s)
        .find(|x| !x.is_finite())
    {
        return Err(CaseError::invalid("start.state", x, "must be finite").into());
    }
    let files = &mut soundings.files();
    output_of(case, run_with(case, base_dir, files, true, Some(start))?)
}

/// The output of a nominal run with its atmosphere.
fn output_of(
    case: &ParSimCase,
    (nominal, air): (sim::RunData, model::Air),
) -> Result<RunOutput, SimError> {
    Ok(RunOutput {
        case: case.clone(),
        stage_names: case.stages.iter().map(|s| s.name.clone()).collect(),
        raw: nominal.rows,
        configs: nominal.configs,
        canopy_rows: nominal.canopy_rows,
        air,
        table: std::sync::OnceLock::new(),
        phases: nominal.phases,
        events: nominal.events,
        summary: nominal.summary,
    })
}

/// The summary of [`run_in`] without the trajectory: for studies, which keep only summaries.
///
/// The result is the same summary, bit for bit, as `run_in(case, base_dir)?.summary()`
/// (including the `mass_margin` variants): the integration, the events and the maxima (found
/// on every step's dense output, not on the output grid) are computed exactly as there; only
/// the output rows and their phase configurations are not stored.
pub fn run_summary_in(case: &ParSimCase, base_dir: Option<&Path>) -> Result<Summary, SimError> {
    run_summary_shared(case, base_dir, &edl_atmos::SoundingCache::new())
}

/// [`run_summary_in`] reading its sounding files through `soundings`, shared with other runs
/// (a study's: each file is parsed once for all of them). The same summary, bit for bit.
pub fn run_summary_shared(
    case: &ParSimCase,
    base_dir: Option<&Path>,
    soundings: &edl_atmos::SoundingCache,
) -> Result<Summary, SimError> {
    run_with(case, base_dir, &mut soundings.files(), false, None)
        .map(|(nominal, _)| nominal.summary)
}

/// Validates `case`, resolves its atmosphere (files through `files`) and runs (from `start`
/// when given) the nominal mass (its summary's warnings:
/// [`case_warnings`], then those of the run) (keeping its output rows
/// if `keep_rows`) and the mass variants; returns the nominal run (its summary with the mass
/// variants) and the atmosphere.
fn run_with(
    case: &ParSimCase,
    base_dir: Option<&Path>,
    files: &mut edl_atmos::SoundingFiles,
    keep_rows: bool,
    start: Option<&InertialState>,
) -> Result<(sim::RunData, model::Air), SimError> {
    case.validate()?;
    let air = load_air(case, base_dir, files)?;
    let mut budget = sim::Budget::start(&case.budget);
    let mut nominal = sim::run_from(case, air.clone(), 1.0, keep_rows, &mut budget, start)?;
    let mut warnings = case_warnings(case);
    warnings.append(&mut nominal.summary.warnings);
    nominal.summary.warnings = warnings;
    if let Some(m) = case.mass_margin {
        for factor in [1.0 - m, 1.0 + m] {
            let v = sim::run_from(case, air.clone(), factor, false, &mut budget, start)?;
            nominal.summary.mass_variants.push(MassVariant {
                mass_factor: factor,
                mass_kg: case.body.mass_kg * factor,
                summary: v.summary,
            });
        }
    }
    Ok((nominal, air))
}

/// Loads the atmosphere and the wind of a (validated) case once, before the run (the only
/// file access): a bad file is the validation error [`ParSimCase::validate_in`] gives.
pub(crate) fn load_air(
    case: &ParSimCase,
    base_dir: Option<&Path>,
    files: &mut edl_atmos::SoundingFiles,
) -> Result<model::Air, SimError> {
    let (atmosphere, wind) = validate::environment(case, base_dir, files)?;
    Ok(model::Air::new(atmosphere, wind, case.ground_altitude_m))
}
