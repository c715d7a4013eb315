//! # edl-parsim: ParSim, 3DOF parachute descent
//!
//! ParSim is the conceptual-design descent simulator of the source paper ("Flight Simulations
//! of the Stratos III Parachute Recovery System", DARE, IAC 2018, section II), done properly: a
//! point mass in the plane of its trajectory over a spherical non-rotating Earth, the US
//! Standard Atmosphere 1976, a body with C_D over Mach per angle of attack, any number of
//! parachute stages with triggers, opening-load models and envelopes, stagnation heating, and
//! the paper's 10 % mass contingency as an option. One case is a RON file:
//!
//! ```no_run
//! let case = edl_parsim::ParSimCase::from_path("examples/stratos3_alpha0.ron".as_ref())?;
//! let out = edl_parsim::run(&case)?;
//! println!("{}", out.print_report());
//! let landing = out.summary().landing.speed_m_s;
//! out.write_trajectory_csv(std::fs::File::create("trajectory.csv")?)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Model
//!
//! The paper's assumptions (section II), kept: 2-D trajectory; US76 (COESA); homogeneous
//! spherical non-rotating Earth, gravity μ/r²; no wind; angle of attack constant per phase;
//! C_D a function of Mach and α only; canopy drag parallel to the free stream and added to the
//! body's drag; the canopy's C_D constant during inflation (only the area changes). Equation 1
//! of the paper (forces in the local horizon frame) is integrated in Earth-centred Cartesian
//! coordinates of the trajectory plane, state (x, z, v_x, v_z), which has no singularity at
//! zero speed, in vertical flight or at orbital speed (equations below). A flat-Earth,
//! constant-g option (`earth.model: Flat`) exists for comparisons and the analytic tests.
//!
//! ### Equations of motion
//! With r = |(x, z)|, altitude h = r − R, up û = (x, z)/r, downrange ê = (z, −x)/r:
//!
//! ÿ = −μ·r/r³ − (ρ(h)·V·C_DA(t, M)/(2m))·v,  C_DA = C_D,body(M, α)·A_ref·[body drag on]
//! + Σ_i C_D0,i·f_i(M)·S_0,i·a_i(t),
//!
//! where a_i(t) is stage i's drag-area fraction (0 before line stretch and after release, the
//! opening law while inflating, 1 open; [`opening`]). Derived outputs: range R·θ,
//! θ = atan2(x, z) unwrapped; horizontal speed v·ê, vertical speed v·û (positive up);
//! flight-path angle atan2(v·û, v·ê); Mach V/a(h); q = ½ρV²; heat flux
//! q̇ = k·√(ρ/r_n)·V³ (Sutton–Graves, k = 1.7415e-4 SI for Earth, edl-core); heat load ∫q̇ dt.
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
//! candidate, and where the one-sided slopes at the two ends of a step change sign from + to −
//! a golden-section search on the step's interpolant locates the interior maximum (to 1e-7 of
//! the step). The heat load is integrated step by step with the end-corrected trapezoidal rule
//! h/2·(q̇₀ + q̇₁) + h²/12·(q̇₀' − q̇₁') (Euler–Maclaurin, fourth order, the slopes from the
//! same one-sided differences).
//!
//! ## Case file
//!
//! RON, starting `ParSimCase(`; every struct denies unknown fields; units are SI and in the
//! field names, angles in degrees in the file. `Option` fields may be written bare
//! (`area_m2: 0.2`) or as `Some(0.2)`; omitted fields take the defaults below. Examples:
//! `examples/stratos3_alpha0.ron`, `stratos3_alpha90.ron`, `aspire_sr01.ron`,
//! `drama_sphere.ron`, `supermax.ron`, `stratos2plus.ron`. The case round-trips losslessly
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
//! | `atmosphere` | `Us76` \| `Constant(density_kg_m3:, speed_of_sound_m_s:)` \| `Model(<edl-atmos AtmosphereModel>)` | `Us76` | below | US76 is clamped outside −5 … 1000 km; a `Model(Table(path:))` sounding is read when the run starts, relative to the case file's folder with [`run_in`] (the working directory with [`run`]) |
//! | `initial` | [`Initial`] | required | below | state at release |
//! | `body` | [`Body`] | required | below | the descending body |
//! | `stages` | list of [`Stage`] | `[]` | at most 100 | canopies in deployment order |
//! | `ballistic` | bool | `false` | | allows an empty `stages` (a free fall) |
//! | `ground_altitude_m` | m | 0 | [−20 000, 100 000]; ≥ −5000 with `Model(Us76)` | landing altitude |
//! | `mass_margin` | fraction | none | [0, 0.9], and (1 ± m)·mass in `body.mass_kg`'s range | also runs (1 ± m)·mass (the paper's 0.1) |
//! | `integration` | [`Integration`] | paper's | below | tolerances, steps, output |
//! | `budget` | `(max_steps:, max_wall_time_s:)` | 2 000 000 steps, 120 s | [1, 1e9] steps, [0.001, 86 400] s | work budget of the run ([`edl_core::budget`]) |
//!
//! `earth`:
//!
//! | field | unit | default | allowed |
//! |---|---|---|---|
//! | `model` | `Spherical` \| `Flat` | `Spherical` | |
//! | `radius_m` | m | 6 371 000 | [1e5, 1e8] |
//! | `mu_m3_s2` | m³/s² | 3.986004418e14 | [1e9, 1e18] |
//! | `flat_g_m_s2` | m/s² | 9.80665 | [0.01, 100] (`Flat` only) |
//!
//! `atmosphere`: `Constant(density_kg_m3:` [0, 1000] kg/m³`, speed_of_sound_m_s:` [1, 10 000]
//! m/s`)`; `Model(Exponential((surface_density_kg_m3:` [1e-9, 1000]`, scale_height_m:` [100,
//! 1e6]`, temperature_k:` [1, 10 000]`, molar_mass_kg_mol:` [0.001, 1]`)))`; with `Model(Us76)`
//! (not clamped) `initial.altitude_m` ≤ 1e6 m and `ground_altitude_m` ≥ −5000 m.
//!
//! `initial`:
//!
//! | field | unit | default | allowed |
//! |---|---|---|---|
//! | `altitude_m` | m | required | [−20 000, 1e7], at least 0.001 m above `ground_altitude_m`; ≤ 1e6 with `Us76` |
//! | `range_m` | m | 0 | [−1e9, 1e9] |
//! | `speed_m_s` | m/s | required | [0, 30 000] (0: a drop from rest) |
//! | `flight_path_angle_deg` | deg | 0 | [−90, 90], above the horizontal |
//! | `time_s` | s | 0 | [−1e6, 1e6] |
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
//! | `name` | | required | non-empty, unique, no `,` `"` or line break | names the column `force_<name>_N` |
//! | `area_m2` or `nominal_diameter_m` | m², m | one required | [1e-4, 1e4] m², [0.01, 200] m | S0 (S0 = π D0²/4) |
//! | `cd0` | – | required | [0.001, 10] | C_D at M = 0 on S0 |
//! | `cd_mach_factor` | table | none | Mach [0, 200], factor [0, 100] | C_D(M) = cd0·f(M) |
//! | `trigger` | [`Trigger`] | required | below | when the stage is deployed |
//! | `delay_s` | s | 0 | [0, 1e4] | trigger → line stretch (no drag meanwhile) |
//! | `inflation` | [`Inflation`] | required | below | opening model |
//! | `line_length_m` | m | none | [0.01, 1000] | reported only: the paper's model has no line-stretch dynamics |
//! | `release_previous` | bool | `false` | not on the first stage | the previous stage is cut away at this stage's line stretch |
//! | `body_alpha_after_deg` | deg | unchanged | [0, 180] | body angle of attack from this line stretch on |
//! | `envelope` | [`Envelope`] | no checks | `max_force_N` [0.001, 1e9] N; `dynamic_pressure_Pa: (min:` [0, 1e8]`, max:` (0, 1e8]`)` Pa; `mach: (min:` [0, 200]`, max:` (0, 200]`)`; min ≤ max | limits checked at deployment and over the opening |
//!
//! Triggers ([`Trigger`]): `AltitudeBelow(altitude_m:)` ([−20 000, 1e7] m, above the ground;
//! falling through; at once if armed below), `TimeAfterRelease(time_s:)` ([0, 1e6] s, before
//! `max_time_s`; after `initial.time_s`; at once if armed later), `TimeAfterPrevious(time_s:)`
//! (the same range; after the previous stage's trigger), `MachBelow(mach:)` ((0, 200]) and
//! `DynamicPressureBelow(dynamic_pressure_Pa:)` ((0, 1e8] Pa) (a downward crossing after
//! arming: "after the peak"), `FirstOf(triggers: [..])` (at least one). A trigger that can never
//! fire (an altitude at or below the ground, a time at or beyond `max_time_s`, an empty
//! `FirstOf`) is a validation error; a trigger above the initial altitude is allowed (it fires
//! when armed).
//!
//! Inflation ([`Inflation`]; equations in [`opening`]): `Instant`;
//! `Paper(inflation_time_s:` [0.001, 1000] s`, shock_load_factor:` [1, 10]`)`;
//! `FillTime(fill_time_s:` [0.001, 1000] s ` | fill_constant:` [0.1, 1000]`, exponent:` [0.1,
//! 10], default 1`, overinflation: (factor:` [1, 10]`, decay_time_s:` [0.001, 1000] s`))`. A
//! first stage with `fill_constant` that reaches line stretch at release from rest (speed 0, no
//! delay, a trigger true at release) is rejected: its fill time n·D0/V is undefined.
//!
//! Envelope checks: the q and Mach ranges at line stretch, the maximum against the stage's
//! peak reported load; each with pass/fail and a margin (1 − value/limit for the force; the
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
//! stage; an initial state at or below the ground; an output grid over its size budget. A
//! sounding file (`Model(Table(path:))`) is read when the run starts: a missing or bad one is a
//! [`SimError::Atmosphere`].
//!
//! ## Outputs ([`RunOutput`])
//! - Trajectory (`trajectory_columns`, `series`, `write_trajectory_csv`): a row every
//!   `output_step_s` and at every event (the row at an event has the configuration after it),
//!   columns `time_s, altitude_m, range_m, speed_m_s, horizontal_speed_m_s,
//!   vertical_speed_m_s, flight_path_angle_deg, mach, dynamic_pressure_Pa, density_kg_m3,
//!   body_drag_N, force_<stage>_N…, total_force_N, deceleration_g, heat_flux_W_m2, phase`.
//!   `force_<stage>_N` is the stage's *reported* load (for the `paper` model, with the C_k
//!   triangle); `total_force_N` = body drag + Σ reported loads; `deceleration_g` =
//!   total_force_N/(m·g0); `phase` is `free_fall`, `<stage>_deploying`, `<stage>_inflating`,
//!   `<stage>_overinflated`, `<stage>_open` (the latest stage), or `landed`. The columns are
//!   derived from the recorded states when first asked for.
//! - Events (`events`, `write_events_csv`): `release`, `trigger`, `line_stretch`, `full_open`,
//!   `overinflation_end`, `released`, `landing`, with the full state (and the Cartesian state
//!   vector).
//! - [`Summary`] (`summary.json`): `initial`, `landing.{time_s, speed_m_s, range_m, ..}`,
//!   `max_speed.{speed_m_s, time_s, altitude_m}`, `max_mach`, `max_dynamic_pressure_Pa`,
//!   `max_heat_flux_W_m2`, `heat_load_J_m2`, `max_deceleration_g` (each `*_at` with time and
//!   altitude), `stages[]` in deployment order with `name`, `deploy.{time_s, altitude_m,
//!   speed_m_s, mach, dynamic_pressure_Pa, ..}` (at the trigger), `line_stretch`, `full_open`,
//!   `peak_force.{force_N, time_s, altitude_m}`, `steady_force_at_full_open_n`,
//!   `envelope.{pass, max_force, dynamic_pressure, mach}`; `envelope_pass`, `stats`, and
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
//! | event times, tight (1e-11) vs default tolerance, all six examples | worst 6.0e-4 s | | 0.01 s |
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
//! One Stratos III α = 0 run with its summary (538 steps, 3234 right-hand sides, 3180 recorded
//! output times) takes about 0.39 ms of CPU time (benches/benches/parsim.rs; figures and
//! conditions in benches/README.md), against the issue's 0.5 ms. About 40 % of it is the US76
//! evaluation. The hot path allocates nothing per step; the trajectory columns are derived
//! only when read, so a study that keeps only summaries does not pay for them.
#![warn(missing_docs)]

use std::path::Path;

mod case;
mod error;
mod events;
mod geometry;
mod model;
pub mod opening;
mod output;
mod recorder;
mod sim;
mod stages;
mod validate;
mod warnings;

pub use case::{
    AlphaTable, AtmosphereSpelling, Body, BodyDrag, DEFAULT_EARTH_MU_M3_S2, DEFAULT_EARTH_RADIUS_M,
    DEFAULT_FLAT_G_M_S2, Earth, EarthModel, Envelope, Inflation, Initial, Integration, LaunchSite,
    Overinflation, ParSimCase, Range, Stage, Trigger,
};
pub use error::{CaseError, Location, SimError, StateReached};
pub use output::{
    At, EnvelopeResult, Event, InitialSummary, Landing, LimitCheck, MAX_OUTPUT_GRID_ROWS,
    MAX_STAGES, MAX_TRAJECTORY_SAMPLES, MassVariant, MaxSpeed, PeakForce, RangeCheck, RunOutput,
    RunStats, StageSummary, StateAt, Summary,
};
pub use warnings::case_warnings;

/// Validates and runs a case: the nominal mass, and with `mass_margin` also (1 ± margin)·mass
/// (their summaries in [`Summary::mass_variants`]; the trajectory is the nominal one).
/// A `Model(Table(path:))` sounding is read relative to the working directory; see [`run_in`].
pub fn run(case: &ParSimCase) -> Result<RunOutput, SimError> {
    run_in(case, None)
}

/// [`run`] with a relative sounding-file path in the case resolved against `base_dir` (the
/// case file's folder).
pub fn run_in(case: &ParSimCase, base_dir: Option<&Path>) -> Result<RunOutput, SimError> {
    let (nominal, air) = run_with(case, base_dir, true)?;
    Ok(RunOutput {
        case: case.clone(),
        stage_names: case.stages.iter().map(|s| s.name.clone()).collect(),
        raw: nominal.rows,
        configs: nominal.configs,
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
    run_with(case, base_dir, false).map(|(nominal, _)| nominal.summary)
}

/// Validates `case`, resolves its atmosphere and runs the nominal mass (its summary's warnings:
/// [`case_warnings`], then those of the run) (keeping its output rows
/// if `keep_rows`) and the mass variants; returns the nominal run (its summary with the mass
/// variants) and the atmosphere.
fn run_with(
    case: &ParSimCase,
    base_dir: Option<&Path>,
    keep_rows: bool,
) -> Result<(sim::RunData, model::Air), SimError> {
    case.validate()?;
    let air = load_air(case, base_dir)?;
    let mut budget = sim::Budget::start(&case.budget);
    let mut nominal = sim::run_once(case, air.clone(), 1.0, keep_rows, &mut budget)?;
    let mut warnings = case_warnings(case);
    warnings.append(&mut nominal.summary.warnings);
    nominal.summary.warnings = warnings;
    if let Some(m) = case.mass_margin {
        for factor in [1.0 - m, 1.0 + m] {
            let v = sim::run_once(case, air.clone(), factor, false, &mut budget)?;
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
pub(crate) fn load_air(case: &ParSimCase, base_dir: Option<&Path>) -> Result<model::Air, SimError> {
    let atmosphere = case
        .atmosphere
        .load(base_dir)
        .map_err(|e| validate::atmos_error("atmosphere", &e))?;
    validate::atmosphere_range(case, &atmosphere)?;
    let wind = case
        .wind
        .load(base_dir, &case.wind_perturbation)
        .map_err(|e| validate::atmos_error("wind", &e))?
        .with_ground(case.ground_altitude_m);
    Ok(model::Air {
        atmosphere,
        calm: wind.is_calm(),
        wind,
        ground: case.ground_altitude_m,
    })
}
