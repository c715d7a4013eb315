//! `ParSimCase::validate`: every rule, with the field path it names.
//!
//! edl's input contract (DESIGN.md §5): every number of a case has a finite, physically generous
//! range ([`Bounds`], listed in the crate documentation's field tables), and everything a run
//! would reject for input reasons is rejected here, before any simulation, by `edl check` and
//! `edl run` alike. A message names the field path, the value (6 significant digits) and the
//! allowed range: ``field `earth.radius_m` = 1e-300: must lie in [100000, 1e8] m``.
//!
//! The ranges are wide enough for any descent an EDL engineer would simulate (planets from
//! Ceres to Jupiter, bodies from a gram to a thousand tonnes, speeds to 30 km/s) and narrow
//! enough that no arithmetic of the simulator can overflow, underflow to a hang or produce a
//! NaN from them. Cross-field rules: a trigger that can never fire, a time trigger at or after
//! the time limit, the mass contingency taking the mass out of its range, and the trajectory's
//! size budget ([`MAX_SAMPLES`] rows over `integration.max_time_s`), `initial.range_m` together
//! with `launch_site`, and the atmosphere's cover of the release altitude and the ground (the
//! one out-of-range policy, crate documentation). Atmosphere and wind parameter errors from
//! edl-atmos are named `atmosphere.<field>`, `wind.<field>`, `wind_perturbation.<field>`; a
//! file's content error keeps the file and line ([`files`], with `validate_in`).

use edl_core::limits::{Bounds, format_number};
use edl_core::table::Table1D;

use std::path::Path;

use edl_atmos::{AtmosError, Atmosphere, LoadedAtmosphere};

use crate::case::{BodyDrag, EarthModel, Envelope, ParSimCase, Range, Trigger};
use crate::error::{CaseError, ValueText};

type R = Result<(), CaseError>;

/// `earth.radius_m`: Ceres (470 km) to beyond Jupiter.
pub(crate) const EARTH_RADIUS: Bounds = Bounds::closed(1e5, 1e8, "m");
/// `earth.mu_m3_s2`: Ceres (6.3e10) to Jupiter (1.3e17).
pub(crate) const EARTH_MU: Bounds = Bounds::closed(1e9, 1e18, "m³/s²");
/// `earth.flat_g_m_s2`.
pub(crate) const FLAT_G: Bounds = Bounds::closed(0.01, 100.0, "m/s²");
/// `earth.rotation_rad_s` (Venus turns backwards: negative allowed; Jupiter 1.8e-4).
pub(crate) const ROTATION: Bounds = Bounds::closed(-1e-3, 1e-3, "rad/s");
/// Latitudes (`initial.latitude_deg`, `launch_site.latitude_deg`).
pub(crate) const LATITUDE: Bounds = Bounds::closed(-90.0, 90.0, "deg");
/// Longitudes (`initial.longitude_deg`, `launch_site.longitude_deg`).
pub(crate) const LONGITUDE: Bounds = Bounds::below(-180.0, 360.0, "deg");
/// `initial.heading_deg`.
pub(crate) const HEADING: Bounds = Bounds::below(0.0, 360.0, "deg");
/// The flat planet's latitude–longitude mapping is singular at the poles: `initial` and
/// `launch_site` latitudes with `earth.model: Flat` lie within this of the equator.
pub(crate) const FLAT_LATITUDE: Bounds = Bounds::closed(-89.0, 89.0, "deg");
/// `ground_altitude_m` (Dead Sea to beyond Olympus Mons).
pub(crate) const GROUND_ALTITUDE: Bounds = Bounds::closed(-2e4, 1e5, "m");
/// `initial.altitude_m` and trigger altitudes.
pub(crate) const ALTITUDE: Bounds = Bounds::closed(-2e4, 1e7, "m");
/// The smallest height of the release above the ground \[m\]: a start closer to the ground
/// than that is a landing, not a case (the ground crossing could not be located from it).
const MIN_HEIGHT_ABOVE_GROUND_M: f64 = 1e-3;
/// `initial.range_m`.
pub(crate) const RANGE: Bounds = Bounds::closed(-1e9, 1e9, "m");
/// `initial.speed_m_s` (0: a drop from rest).
pub(crate) const SPEED: Bounds = Bounds::closed(0.0, 3e4, "m/s");
/// `initial.flight_path_angle_deg`.
pub(crate) const FLIGHT_PATH_ANGLE: Bounds = Bounds::closed(-90.0, 90.0, "deg");
/// `initial.time_s`.
pub(crate) const INITIAL_TIME: Bounds = Bounds::closed(-1e6, 1e6, "s");
/// `body.mass_kg` (also each mass of `mass_margin`).
pub(crate) const MASS: Bounds = Bounds::closed(1e-3, 1e6, "kg");
/// `body.diameter_m`.
pub(crate) const DIAMETER: Bounds = Bounds::closed(1e-3, 100.0, "m");
/// `body.reference_area_m2`.
pub(crate) const REFERENCE_AREA: Bounds = Bounds::closed(1e-6, 1e4, "m²");
/// `body.nose_radius_m`.
pub(crate) const NOSE_RADIUS: Bounds = Bounds::closed(1e-4, 100.0, "m");
/// Angles of attack (`body.alpha_deg`, tables, `body_alpha_after_deg`).
pub(crate) const ALPHA: Bounds = Bounds::closed(0.0, 180.0, "deg");
/// Drag coefficients and C_D factors (body tables, `cd_mach_factor`; 0: no drag).
pub(crate) const DRAG_COEFFICIENT: Bounds = Bounds::closed(0.0, 100.0, "");
/// Mach breakpoints of the drag tables, Mach triggers and envelopes.
pub(crate) const MACH: Bounds = Bounds::closed(0.0, 200.0, "");
/// `stages[].area_m2`.
pub(crate) const STAGE_AREA: Bounds = Bounds::closed(1e-4, 1e4, "m²");
/// `stages[].nominal_diameter_m`.
pub(crate) const STAGE_DIAMETER: Bounds = Bounds::closed(0.01, 200.0, "m");
/// `stages[].cd0`.
pub(crate) const CD0: Bounds = Bounds::closed(1e-3, 10.0, "");
/// Time triggers (also below `integration.max_time_s`).
pub(crate) const TRIGGER_TIME: Bounds = Bounds::closed(0.0, 1e6, "s");
/// A barometric sensor's `noise_m` (one standard deviation).
pub(crate) const SENSOR_NOISE: Bounds = Bounds::closed(0.0, 1e4, "m");
/// A barometric sensor's `lag_s` (first-order time constant).
pub(crate) const SENSOR_LAG: Bounds = Bounds::closed(0.0, 1e3, "s");
/// A barometric sensor's `sample_rate_hz` (also at most 1e8 samples over `max_time_s`).
pub(crate) const SENSOR_RATE: Bounds = Bounds::above(0.0, 1e4, "Hz");
/// `MachBelow(mach:)`.
pub(crate) const TRIGGER_MACH: Bounds = Bounds::above(0.0, 200.0, "");
/// `DynamicPressureBelow(dynamic_pressure_Pa:)` and the envelopes' q.
pub(crate) const DYNAMIC_PRESSURE: Bounds = Bounds::above(0.0, 1e8, "Pa");
/// `stages[].delay_s`.
pub(crate) const DELAY: Bounds = Bounds::closed(0.0, 1e4, "s");
/// `stages[].line_length_m`.
pub(crate) const LINE_LENGTH: Bounds = Bounds::closed(0.01, 1e3, "m");
/// `envelope.max_force_N`.
pub(crate) const MAX_FORCE: Bounds = Bounds::closed(1e-3, 1e9, "N");
/// The lower end of an envelope range (q, Mach).
pub(crate) const ENVELOPE_MIN_Q: Bounds = Bounds::closed(0.0, 1e8, "Pa");
/// `mass_margin`.
pub(crate) const MASS_MARGIN: Bounds = Bounds::closed(0.0, 0.9, "");
/// `integration.rtol`.
pub(crate) const RTOL: Bounds = Bounds::closed(1e-14, 0.1, "");
/// `integration.atol`.
pub(crate) const ATOL: Bounds = Bounds::closed(1e-14, 10.0, "");
/// `integration.max_step_free_fall_s`.
pub(crate) const MAX_STEP: Bounds = Bounds::closed(1e-4, 1e4, "s");
/// `integration.max_step_inflation_fraction`.
pub(crate) const MAX_STEP_FRACTION: Bounds = Bounds::closed(1e-4, 1.0, "");
/// `integration.output_step_s` (also at least `max_time_s / MAX_SAMPLES`).
pub(crate) const OUTPUT_STEP: Bounds = Bounds::closed(1e-4, 1e4, "s");
/// `integration.max_time_s`.
pub(crate) const MAX_TIME: Bounds = Bounds::closed(1e-3, 1e6, "s");
/// The trajectory's size budget: at most this many output rows on the `output_step_s` grid
/// over `max_time_s`, checked before anything is allocated.
pub(crate) const MAX_SAMPLES: f64 = crate::output::MAX_OUTPUT_GRID_ROWS as f64;

/// `v` must lie in `bounds`; the error states the range.
pub(crate) fn within(field: &str, v: f64, bounds: Bounds) -> R {
    bounds
        .check(v)
        .map_err(|reason| CaseError::invalid(field, v, &reason))
}

/// Every value of `values` in `bounds`; the first one outside is named `{field}[i]` (the
/// path is formatted only then: `run` validates too, and tables are long).
fn all_within(field: &str, values: &[f64], bounds: Bounds) -> R {
    match values.iter().position(|&v| !bounds.contains(v)) {
        None => Ok(()),
        Some(i) => within(&format!("{field}[{i}]"), values[i], bounds),
    }
}

fn table_within(field: &str, t: &Table1D, x: Bounds, y: Bounds) -> R {
    all_within(&format!("{field}.x"), t.x(), x)?;
    all_within(&format!("{field}.y"), t.y(), y)?;
    Ok(())
}

fn range(field: &str, r: &Range, min: Bounds, max: Bounds) -> R {
    within(&format!("{field}.min"), r.min, min)?;
    within(&format!("{field}.max"), r.max, max)?;
    if r.min > r.max {
        return Err(CaseError::invalid(
            format!("{field}.min"),
            r.min,
            &format!("must not exceed max ({})", format_number(r.max)),
        ));
    }
    Ok(())
}

fn envelope(field: &str, e: &Envelope) -> R {
    if let Some(f) = e.max_force_n {
        within(&format!("{field}.max_force_N"), f, MAX_FORCE)?;
    }
    if let Some(r) = &e.dynamic_pressure_pa {
        range(
            &format!("{field}.dynamic_pressure_Pa"),
            r,
            ENVELOPE_MIN_Q,
            DYNAMIC_PRESSURE,
        )?;
    }
    if let Some(r) = &e.mach {
        range(&format!("{field}.mach"), r, MACH, TRIGGER_MACH)?;
    }
    Ok(())
}

fn trigger(field: &str, t: &Trigger, case: &ParSimCase) -> R {
    let t_max = case.integration.max_time_s;
    match t {
        Trigger::AltitudeBelow { altitude_m } => trigger_altitude(field, *altitude_m, case)?,
        Trigger::TimeAfterRelease { time_s } | Trigger::TimeAfterPrevious { time_s } => {
            trigger_time(&format!("{field}.time_s"), *time_s, t_max)?;
        }
        Trigger::BarometricBelow { altitude_m, sensor } => {
            trigger_altitude(field, *altitude_m, case)?;
            baro_sensor(&format!("{field}.sensor"), sensor, t_max)?;
        }
        Trigger::AfterApogee { delay_s, sensor } => {
            trigger_time(&format!("{field}.delay_s"), *delay_s, t_max)?;
            baro_sensor(&format!("{field}.sensor"), sensor, t_max)?;
        }
        Trigger::MachBelow { mach } => {
            within(&format!("{field}.mach"), *mach, TRIGGER_MACH)?;
        }
        Trigger::DynamicPressureBelow {
            dynamic_pressure_pa,
        } => {
            within(
                &format!("{field}.dynamic_pressure_Pa"),
                *dynamic_pressure_pa,
                DYNAMIC_PRESSURE,
            )?;
        }
        Trigger::FirstOf { triggers } => {
            if triggers.is_empty() {
                return Err(CaseError::invalid(
                    format!("{field}.triggers"),
                    "[]",
                    "can never fire: FirstOf needs at least one trigger",
                ));
            }
            for (i, t) in triggers.iter().enumerate() {
                trigger(&format!("{field}.triggers[{i}]"), t, case)?;
            }
        }
    }
    Ok(())
}

/// A trigger altitude: in range and above the ground.
fn trigger_altitude(field: &str, altitude_m: f64, case: &ParSimCase) -> R {
    let f = format!("{field}.altitude_m");
    within(&f, altitude_m, ALTITUDE)?;
    if altitude_m <= case.ground_altitude_m {
        return Err(CaseError::invalid(
            f,
            altitude_m,
            &format!(
                "can never fire: the run ends on the ground first (ground_altitude_m = {})",
                format_number(case.ground_altitude_m)
            ),
        ));
    }
    Ok(())
}

/// A trigger time (or delay): in range and before `integration.max_time_s`.
fn trigger_time(field: &str, time_s: f64, t_max: f64) -> R {
    within(field, time_s, TRIGGER_TIME)?;
    if time_s >= t_max {
        return Err(CaseError::invalid(
            field,
            time_s,
            &format!(
                "can never fire: not before integration.max_time_s = {} s",
                format_number(t_max)
            ),
        ));
    }
    Ok(())
}

/// A barometric sensor: noise, lag and rate in range, and its samples over the run within
/// [`crate::sensor::MAX_SENSOR_SAMPLES`].
fn baro_sensor(field: &str, s: &crate::case::BaroSensor, t_max: f64) -> R {
    within(&format!("{field}.noise_m"), s.noise_m, SENSOR_NOISE)?;
    within(&format!("{field}.lag_s"), s.lag_s, SENSOR_LAG)?;
    let f = format!("{field}.sample_rate_hz");
    within(&f, s.sample_rate_hz, SENSOR_RATE)?;
    let max_rate = crate::sensor::MAX_SENSOR_SAMPLES / t_max;
    if s.sample_rate_hz > max_rate {
        return Err(CaseError::invalid(
            f,
            s.sample_rate_hz,
            &format!(
                "must be at most {} Hz: {} samples at the most over integration.max_time_s = {} s",
                format_number(max_rate),
                format_number(crate::sensor::MAX_SENSOR_SAMPLES),
                format_number(t_max)
            ),
        ));
    }
    Ok(())
}

fn earth(case: &ParSimCase) -> R {
    let e = &case.earth;
    within("earth.radius_m", e.radius_m, EARTH_RADIUS)?;
    within("earth.mu_m3_s2", e.mu_m3_s2, EARTH_MU)?;
    match e.model {
        EarthModel::Flat => within("earth.flat_g_m_s2", e.flat_g_m_s2, FLAT_G)?,
        EarthModel::RotatingSphere => within("earth.rotation_rad_s", e.rotation_rad_s, ROTATION)?,
        EarthModel::Wgs84 => {
            within("earth.rotation_rad_s", e.rotation_rad_s, ROTATION)?;
            gravity(&e.gravity)?;
        }
        EarthModel::Spherical => {}
    }
    Ok(())
}

/// `earth.gravity` of `Wgs84`: the sphere's ranges for μ and the radius, J2 in [−0.1, 0.1].
fn gravity(g: &edl_core::gravity::GravityModel) -> R {
    use edl_core::gravity::GravityModel;
    const J2: Bounds = Bounds::closed(-0.1, 0.1, "");
    match *g {
        GravityModel::PointMass { mu_m3_s2 } => {
            within("earth.gravity.PointMass.mu_m3_s2", mu_m3_s2, EARTH_MU)
        }
        GravityModel::J2 {
            mu_m3_s2,
            j2,
            radius_m,
        } => {
            within("earth.gravity.J2.mu_m3_s2", mu_m3_s2, EARTH_MU)?;
            within("earth.gravity.J2.j2", j2, J2)?;
            within("earth.gravity.J2.radius_m", radius_m, EARTH_RADIUS)
        }
        GravityModel::Wgs84Normal => Ok(()),
        other => Err(CaseError::invalid(
            "earth.gravity",
            format!("{other:?}"),
            "is not a gravity model this version of edl-parsim supports",
        )),
    }
}

/// An edl-atmos error of the `atmosphere` or `wind` field as a validation error: a parameter
/// error names `<prefix>.<its field>`; a file's content error keeps the file and its line
/// (in the reason and the location); anything else names `<prefix>`.
pub(crate) fn atmos_error(prefix: &str, e: &AtmosError) -> CaseError {
    if let Some((field, value, reason)) = e.parameter() {
        return CaseError::invalid(format!("{prefix}.{field}"), value, &reason);
    }
    match e {
        // a row of the sounding: located at its line in the sounding file
        AtmosError::InvalidSounding { path, line, reason } if *line > 0 => CaseError::Invalid {
            location: Box::new(crate::error::Location {
                file: path.clone(),
                line: Some(*line),
                column: None,
            }),
            field: format!("{prefix}.path"),
            value: format!("{path:?}"),
            reason: reason.clone(),
        },
        // the sounding as a whole: located at the field naming it in the case file
        AtmosError::InvalidSounding { path, .. } => CaseError::invalid(
            format!("{prefix}.path"),
            format!("{path:?}"),
            &e.to_string(),
        ),
        AtmosError::Io { path, .. } => CaseError::invalid(
            format!("{prefix}.path"),
            format!("{path:?}"),
            &e.to_string(),
        ),
        _ => CaseError::invalid(prefix, "", &e.to_string()),
    }
}

/// Whether the atmosphere model reads a file (checked by [`files`], not by [`validate`]).
fn reads_file(m: &edl_atmos::AtmosphereModel) -> bool {
    !matches!(
        m,
        edl_atmos::AtmosphereModel::Us76
            | edl_atmos::AtmosphereModel::Exponential(..)
            | edl_atmos::AtmosphereModel::Constant { .. }
    )
}

/// The models without files: loaded (their parameters checked) and their range checked.
fn atmosphere(case: &ParSimCase) -> R {
    if reads_file(&case.atmosphere) {
        return Ok(());
    }
    let air = case
        .atmosphere
        .load(None)
        .map_err(|e| atmos_error("atmosphere", &e))?;
    atmosphere_range(case, &air)
}

/// The one out-of-range policy (crate documentation): the atmosphere must cover the release
/// altitude and the ground; in between a failure ends the run naming the altitude.
pub(crate) fn atmosphere_range(case: &ParSimCase, air: &LoadedAtmosphere) -> R {
    for (field, h) in [
        ("initial.altitude_m", case.initial.altitude_m),
        ("ground_altitude_m", case.ground_altitude_m),
    ] {
        if let Err(e) = air.state(h) {
            return Err(CaseError::invalid(
                field,
                h,
                &format!("lies outside the atmosphere model: {e}"),
            ));
        }
    }
    Ok(())
}

/// What needs the case file's folder: the atmosphere's and the wind's files.
pub(crate) fn files(case: &ParSimCase, base_dir: Option<&Path>) -> R {
    environment(case, base_dir, &mut edl_atmos::SoundingFiles::new()).map(|_| ())
}

/// The atmosphere and the wind of a case, loaded (files read, a file serving both parsed
/// once through `files`) and checked: the atmosphere must cover the release altitude and the
/// ground.
pub(crate) fn environment(
    case: &ParSimCase,
    base_dir: Option<&Path>,
    files: &mut edl_atmos::SoundingFiles,
) -> Result<(LoadedAtmosphere, edl_atmos::LoadedWind), CaseError> {
    let air = case
        .atmosphere
        .load_with(base_dir, files)
        .map_err(|e| atmos_error("atmosphere", &e))?;
    atmosphere_range(case, &air)?;
    let wind = case
        .wind
        .load_with(base_dir, &case.wind_perturbation, files)
        .map_err(|e| atmos_error("wind", &e))?
        .with_ground(case.ground_altitude_m);
    Ok((air, wind))
}

/// The wind and its perturbation without files (a file-reading profile is checked by
/// [`files`]).
fn wind(case: &ParSimCase) -> R {
    case.wind_perturbation
        .validate()
        .map_err(|e| atmos_error("wind_perturbation", &e))?;
    case.wind.validate().map_err(|e| atmos_error("wind", &e))
}

fn geography(case: &ParSimCase) -> R {
    let i = &case.initial;
    let lat_bounds = if case.earth.model == EarthModel::Flat {
        FLAT_LATITUDE
    } else {
        LATITUDE
    };
    within("initial.latitude_deg", i.latitude_deg, lat_bounds)?;
    within("initial.longitude_deg", i.longitude_deg, LONGITUDE)?;
    within("initial.heading_deg", i.heading_deg, HEADING)?;
    if let Some(site) = &case.launch_site {
        within("launch_site.latitude_deg", site.latitude_deg, lat_bounds)?;
        within("launch_site.longitude_deg", site.longitude_deg, LONGITUDE)?;
        within("launch_site.altitude_m", site.altitude_m, GROUND_ALTITUDE)?;
        if i.range_m != 0.0 {
            return Err(CaseError::invalid(
                "initial.range_m",
                i.range_m,
                "must be 0 with launch_site: range_m places the launch site range_m back along \
                 the heading (the 2-D meaning), which launch_site already gives",
            ));
        }
    }
    Ok(())
}

fn initial(case: &ParSimCase) -> R {
    let i = &case.initial;
    within("ground_altitude_m", case.ground_altitude_m, GROUND_ALTITUDE)?;
    within("initial.altitude_m", i.altitude_m, ALTITUDE)?;
    if i.altitude_m < case.ground_altitude_m + MIN_HEIGHT_ABOVE_GROUND_M {
        return Err(CaseError::invalid(
            "initial.altitude_m",
            i.altitude_m,
            &format!(
                "must lie at least {} m above the ground (ground_altitude_m = {})",
                format_number(MIN_HEIGHT_ABOVE_GROUND_M),
                format_number(case.ground_altitude_m)
            ),
        ));
    }
    within("initial.range_m", i.range_m, RANGE)?;
    within("initial.speed_m_s", i.speed_m_s, SPEED)?;
    within(
        "initial.flight_path_angle_deg",
        i.flight_path_angle_deg,
        FLIGHT_PATH_ANGLE,
    )?;
    within("initial.time_s", i.time_s, INITIAL_TIME)
}

fn body_drag(case: &ParSimCase) -> R {
    let b = &case.body;
    let mut alphas = vec![("body.alpha_deg".to_string(), b.alpha_deg)];
    for (k, s) in case.stages.iter().enumerate() {
        if let Some(a) = s.body_alpha_after_deg {
            let f = format!("stages[{k}].body_alpha_after_deg");
            within(&f, a, ALPHA)?;
            alphas.push((f, a));
        }
    }
    match &b.drag {
        BodyDrag::Constant { cd } => within("body.drag.cd", *cd, DRAG_COEFFICIENT),
        BodyDrag::Mach { cd_over_mach } => table_within(
            "body.drag.cd_over_mach",
            cd_over_mach,
            MACH,
            DRAG_COEFFICIENT,
        ),
        BodyDrag::PerAlpha { tables } => {
            if tables.is_empty() {
                return Err(CaseError::invalid(
                    "body.drag.tables",
                    "[]",
                    "needs at least one table",
                ));
            }
            for (k, t) in tables.iter().enumerate() {
                within(
                    &format!("body.drag.tables[{k}].alpha_deg"),
                    t.alpha_deg,
                    ALPHA,
                )?;
                table_within(
                    &format!("body.drag.tables[{k}].cd_over_mach"),
                    &t.cd_over_mach,
                    MACH,
                    DRAG_COEFFICIENT,
                )?;
                for (j, u) in tables.iter().enumerate().take(k) {
                    if u.alpha_deg == t.alpha_deg {
                        return Err(CaseError::invalid(
                            format!("body.drag.tables[{k}].alpha_deg"),
                            t.alpha_deg,
                            &format!("duplicates body.drag.tables[{j}]"),
                        ));
                    }
                }
            }
            for (f, a) in &alphas {
                if !tables.iter().any(|t| (t.alpha_deg - a).abs() < 1e-9) {
                    return Err(CaseError::invalid(
                        f.as_str(),
                        a,
                        "has no drag table in body.drag.tables",
                    ));
                }
            }
            Ok(())
        }
        BodyDrag::MachAlpha { cd_mach_alpha_deg } => {
            let t = cd_mach_alpha_deg;
            let f = "body.drag.cd_mach_alpha_deg";
            all_within(&format!("{f}.x"), t.x(), MACH)?;
            all_within(&format!("{f}.y"), t.y(), ALPHA)?;
            all_within(&format!("{f}.z"), t.z(), DRAG_COEFFICIENT)?;
            Ok(())
        }
    }
}

fn body(case: &ParSimCase) -> R {
    let b = &case.body;
    within("body.mass_kg", b.mass_kg, MASS)?;
    within("body.diameter_m", b.diameter_m, DIAMETER)?;
    // The reference area defaults to π d²/4, which lies in its range for every diameter that
    // does.
    if let Some(a) = b.reference_area_m2 {
        within("body.reference_area_m2", a, REFERENCE_AREA)?;
    }
    within("body.nose_radius_m", b.nose_radius_m, NOSE_RADIUS)?;
    within("body.alpha_deg", b.alpha_deg, ALPHA)?;
    body_drag(case)
}

/// Exactly one of two alternative fields must be given: `Ok((its name, its value))`.
pub(crate) fn one_of<'a>(
    p: &str,
    (name_a, a): (&'a str, Option<f64>),
    (name_b, b): (&'a str, Option<f64>),
) -> Result<(&'a str, f64), CaseError> {
    match (a, b) {
        (Some(v), None) => Ok((name_a, v)),
        (None, Some(v)) => Ok((name_b, v)),
        (None, None) => Err(CaseError::invalid(
            format!("{p}.{name_a}"),
            "None",
            &format!("give {name_a} or {name_b}"),
        )),
        (Some(v), Some(_)) => Err(CaseError::invalid(
            format!("{p}.{name_a}"),
            v,
            &format!("give {name_a} or {name_b}, not both"),
        )),
    }
}

/// Whether `t`, armed at release, fires at once.
fn fires_at_release(t: &Trigger, case: &ParSimCase) -> bool {
    match t {
        Trigger::AltitudeBelow { altitude_m } => *altitude_m >= case.initial.altitude_m,
        Trigger::TimeAfterRelease { time_s } | Trigger::TimeAfterPrevious { time_s } => {
            *time_s == 0.0
        }
        // the first sample of an ideal sensor is the release altitude itself
        Trigger::BarometricBelow { altitude_m, sensor } => {
            sensor.noise_m == 0.0 && *altitude_m >= case.initial.altitude_m
        }
        Trigger::MachBelow { .. }
        | Trigger::DynamicPressureBelow { .. }
        | Trigger::AfterApogee { .. } => false,
        Trigger::FirstOf { triggers } => triggers.iter().any(|t| fires_at_release(t, case)),
    }
}

/// The fill time n·D0/V of a first stage that reaches line stretch at release from rest is
/// undefined (V = 0): rejected here rather than failing when the run gets there; so is that
/// of a reefing step's transition its disreef starts there too (an altitude at or above the
/// release's: [`crate::reefing`]'s "fires at once").
fn fill_time_defined_at_release(case: &ParSimCase, p: &str, s: &crate::case::Stage) -> R {
    if !(case.initial.speed_m_s == 0.0 && s.delay_s == 0.0 && fires_at_release(&s.trigger, case)) {
        return Ok(());
    }
    let undefined = |field: String, n: f64| {
        Err(CaseError::invalid(
            field,
            n,
            "gives an undefined fill time n·D0/V: the stage reaches line stretch at release, \
             where initial.speed_m_s = 0 (give fill_time_s, a delay_s or a later trigger)",
        ))
    };
    if let Some(n) = s.inflation.fill_constant() {
        return undefined(format!("{p}.inflation.fill_constant"), n);
    }
    for (k, step) in s.reefing.iter().enumerate() {
        let at_release = matches!(
            step.disreef,
            crate::reefing::Disreef::AltitudeBelow { altitude_m } if altitude_m >= case.initial.altitude_m
        );
        if !at_release {
            break;
        }
        if let Some(n) = step.inflation.fill_constant() {
            return undefined(format!("{p}.reefing[{k}].inflation.fill_constant"), n);
        }
    }
    Ok(())
}

fn stages(case: &ParSimCase) -> R {
    if case.stages.is_empty() && !case.ballistic {
        return Err(CaseError::invalid(
            "stages",
            "[]",
            "a parachute descent needs at least one stage (set `ballistic: true` for a free fall)",
        ));
    }
    if case.stages.len() > crate::MAX_STAGES {
        return Err(CaseError::invalid(
            "stages",
            case.stages.len().to_string(),
            &format!("at most {} stages", crate::MAX_STAGES),
        ));
    }
    for (k, s) in case.stages.iter().enumerate() {
        let p = format!("stages[{k}]");
        if s.name.trim().is_empty() {
            return Err(CaseError::invalid(
                format!("{p}.name"),
                "\"\"",
                "must not be empty",
            ));
        }
        for (j, u) in case.stages.iter().enumerate().take(k) {
            if u.name == s.name {
                return Err(CaseError::invalid(
                    format!("{p}.name"),
                    &s.name,
                    &format!("duplicates stages[{j}].name"),
                ));
            }
        }
        let (name, v) = one_of(
            &p,
            ("area_m2", s.area_m2),
            ("nominal_diameter_m", s.nominal_diameter_m),
        )?;
        let bounds = if name == "area_m2" {
            STAGE_AREA
        } else {
            STAGE_DIAMETER
        };
        within(&format!("{p}.{name}"), v, bounds)?;
        within(&format!("{p}.cd0"), s.cd0, CD0)?;
        if let Some(t) = &s.cd_mach_factor {
            table_within(&format!("{p}.cd_mach_factor"), t, MACH, DRAG_COEFFICIENT)?;
        }
        trigger(&format!("{p}.trigger"), &s.trigger, case)?;
        within(&format!("{p}.delay_s"), s.delay_s, DELAY)?;
        s.inflation.validate(&format!("{p}.inflation"))?;
        crate::reefing::validate(&p, &s.reefing, case.ground_altitude_m)?;
        if k == 0 {
            fill_time_defined_at_release(case, &p, s)?;
        }
        if let Some(l) = s.line_length_m {
            within(&format!("{p}.line_length_m"), l, LINE_LENGTH)?;
        }
        if let Some(d) = &s.deployment {
            let lightest = case.body.mass_kg * (1.0 - case.mass_margin.unwrap_or(0.0));
            d.validate(&p, s.line_length_m, lightest)?;
        }
        if s.release_previous && k == 0 {
            return Err(CaseError::invalid(
                format!("{p}.release_previous"),
                true,
                "the first stage has no previous stage to release",
            ));
        }
        envelope(&format!("{p}.envelope"), &s.envelope)?;
    }
    Ok(())
}

fn mass_margin(case: &ParSimCase) -> R {
    let Some(m) = case.mass_margin else {
        return Ok(());
    };
    within("mass_margin", m, MASS_MARGIN)?;
    for factor in [1.0 - m, 1.0 + m] {
        let mass = factor * case.body.mass_kg;
        if !MASS.contains(mass) {
            return Err(CaseError::invalid(
                "mass_margin",
                m,
                &format!(
                    "takes the mass to {} kg, outside body.mass_kg's range {MASS}",
                    format_number(mass)
                ),
            ));
        }
    }
    Ok(())
}

fn integration(case: &ParSimCase) -> R {
    let g = &case.integration;
    within("integration.rtol", g.rtol, RTOL)?;
    within("integration.atol", g.atol, ATOL)?;
    within(
        "integration.max_step_free_fall_s",
        g.max_step_free_fall_s,
        MAX_STEP,
    )?;
    within(
        "integration.max_step_inflation_fraction",
        g.max_step_inflation_fraction,
        MAX_STEP_FRACTION,
    )?;
    within("integration.max_time_s", g.max_time_s, MAX_TIME)?;
    within("integration.output_step_s", g.output_step_s, OUTPUT_STEP)?;
    let samples = g.max_time_s / g.output_step_s;
    if samples > MAX_SAMPLES {
        return Err(CaseError::invalid(
            "integration.output_step_s",
            g.output_step_s,
            &format!(
                "must be at least integration.max_time_s / {} = {} s: the trajectory's size \
                 budget is {} rows over max_time_s (lower max_time_s for a finer output)",
                format_number(MAX_SAMPLES),
                format_number(g.max_time_s / MAX_SAMPLES),
                format_number(MAX_SAMPLES)
            ),
        ));
    }
    Ok(())
}

fn budget(case: &ParSimCase) -> R {
    case.budget.check().map_err(|(field, value, reason)| {
        CaseError::invalid(format!("budget.{field}"), value.value_text(), &reason)
    })
}

pub(crate) fn validate(case: &ParSimCase) -> R {
    earth(case)?;
    initial(case)?;
    geography(case)?;
    atmosphere(case)?;
    wind(case)?;
    body(case)?;
    stages(case)?;
    mass_margin(case)?;
    integration(case)?;
    budget(case)
}
