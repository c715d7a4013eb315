//! Every tolerance of the reference comparisons, once, with its source.
//!
//! `cargo xtask validate` prints these as the report's tolerances and the crates' tests assert
//! them; a gate is changed here or nowhere. Issue numbers refer to the project's issue tracker,
//! where each gate was set.

/// Whether `error` is within `tolerance` (`error ≤ tolerance`; a NaN error never is).
pub fn within(error: f64, tolerance: f64) -> bool {
    error <= tolerance
}

/// US76 against the reference table, below 86 km: pressure and density within 1e-5 relative
/// (issue 2; the table is an independent computation of the standard's closed-form layers, so
/// only rounding separates them).
pub const US76_TABLE_LOWER_REL: f64 = 1e-5;

/// US76 against the reference table and the published levels, 86 to 1000 km (86 km itself
/// included, as issue 2 says "from 86 to 1000 km"): pressure and density within 0.2 %
/// relative (issue 2; above 86 km both integrate the species' number densities, with
/// different steps).
pub const US76_UPPER_REL: f64 = 2e-3;

/// US76 against the reference table, every altitude: temperature within 0.01 K (issue 2).
pub const US76_TABLE_TEMPERATURE_K: f64 = 0.01;

/// US76 against the standard's Table I (published levels), below 86 km: temperature, pressure,
/// density and speed of sound within 1e-4 relative (issue 2; Table I prints about 5
/// significant figures).
pub const US76_PUBLISHED_LOWER_REL: f64 = 1e-4;

/// US76 against Table I, every level: temperature within 0.01 K (the file's temperatures have
/// 5–6 digits). Asserted by edl-atmos's tests beside the relative gates.
pub const US76_PUBLISHED_TEMPERATURE_K: f64 = 0.01;

/// US76 against Table I, every level where it is given: speed of sound within 0.01 m/s
/// (Table I gives it to 5 digits). Asserted by edl-atmos's tests beside the relative gates.
pub const US76_PUBLISHED_SPEED_OF_SOUND_M_S: f64 = 0.01;

/// NESC check-case 1 (dragless sphere): altitude and east position within 1 mm of SIM 4 and
/// SIM 5 (issue 5).
pub const NESC_DRAGLESS_POSITION_M: f64 = 1e-3;

/// NESC check-case 2 (tumbling brick): rotation angle between edl's attitude and NASA's within
/// 0.01° of SIM 4 and SIM 5 (issue 5).
pub const NESC_BRICK_ATTITUDE_DEG: f64 = 0.01;

/// NESC check-case 2: each inertial body rate within 0.005 °/s of SIM 4 and SIM 5 (issue 5).
pub const NESC_BRICK_RATE_DEG_S: f64 = 0.005;

/// NESC check-cases 6 and 7 (sphere with drag, still air and steady wind): altitude within
/// 5 mm of SIM 5 (issue 5, TumSim); ParSim's point mass flying them: altitude, east and north
/// position within the same 5 mm (issue 13).
pub const NESC_DRAG_SPHERE_M: f64 = 5e-3;

/// NESC check-cases 9 and 10 (eastward and northward cannonball): altitude and downrange
/// within 1 cm of SIM 5 (issue 5).
pub const NESC_CANNONBALL_M: f64 = 1e-2;

/// ParSim's NESC cases 6 and 7: the integration error, measured as the difference to a run at
/// ten times looser tolerances, must be far below [`NESC_DRAG_SPHERE_M`]: 0.1 mm (issue 13).
pub const NESC_PARSIM_INTEGRATION_M: f64 = 1e-4;
