//! The hand-off report: the state handed from the 6DOF phase to the canopies, the attitude
//! of the parachute bay against the flow, and the deployment check.
//!
//! - `bay_flow_angle_deg`: the angle between the bay's outward normal n̂ (`free_fall.
//!   bay_normal_body`) and the direction the air flows past the body, −v̂_air (TumSim's column
//!   of the same name, [`edl_tumsim::output`]): 0° when the bay faces straight into the wake,
//!   where the drogue can be extracted cleanly; 180° when it faces the oncoming flow. For the
//!   default bay (the base, −x) it is the total angle of attack.
//! - `rate_deg_s`: |ω|, the magnitude of the body rates with respect to inertial space.
//! - The deployment check compares each with its limit (`deployment_check`), as ParSim's
//!   envelopes do ([`LimitCheck`]: pass when value ≤ limit, margin 1 − value/limit); `pass` is
//!   true when every given limit passes (and with no limit given).

use edl_parsim::{GroundPlace, InertialState, LimitCheck};
use edl_tumsim::Sample;
use serde::Serialize;

use crate::case::DeploymentCheck;

/// The state at the hand-off (the end of the free fall = the start of the canopy phases).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Handoff {
    /// What ended the free fall: `trigger_altitude`, `trigger_time`, `trigger_mach`,
    /// `trigger_dynamic_pressure` (the first stage's trigger) or `attitude`
    /// (`free_fall.attitude_handoff`).
    pub reason: String,
    /// Time after release \[s\].
    pub time_s: f64,
    /// Altitude \[m\].
    pub altitude_m: f64,
    /// Geodetic latitude \[deg\].
    pub latitude_deg: f64,
    /// Longitude \[deg\].
    pub longitude_deg: f64,
    /// North of the launch site \[m\].
    pub north_m: f64,
    /// East of the launch site \[m\].
    pub east_m: f64,
    /// ECI position \[m\], handed over bit for bit.
    pub position_eci_m: [f64; 3],
    /// ECI velocity \[m/s\], handed over bit for bit.
    pub velocity_eci_m_s: [f64; 3],
    /// Earth-relative speed \[m/s\].
    pub speed_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure \[Pa\].
    #[serde(rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure_pa: f64,
    /// Angle between the bay normal and the air-relative flow \[deg\].
    pub bay_flow_angle_deg: f64,
    /// Total angle of attack \[deg\].
    pub alpha_total_deg: f64,
    /// Body rates p, q, r with respect to inertial space \[deg/s\].
    pub body_rates_deg_s: [f64; 3],
    /// |ω| \[deg/s\].
    pub rate_deg_s: f64,
    /// 3-2-1 Euler angles yaw, pitch, roll relative to local NED \[deg\].
    pub euler_deg: [f64; 3],
    /// The deployment check.
    pub deployment: DeploymentResult,
}

/// The attitude at the hand-off against `deployment_check`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DeploymentResult {
    /// Every given limit passed.
    pub pass: bool,
    /// The bay–flow angle against `max_bay_flow_angle_deg`.
    pub bay_flow_angle: Option<LimitCheck>,
    /// |ω| against `max_rate_deg_s`.
    pub rate: Option<LimitCheck>,
}

fn limit_check(value: f64, limit: Option<f64>) -> Option<LimitCheck> {
    limit.map(|limit| LimitCheck {
        value,
        limit,
        margin: 1.0 - value / limit,
        pass: value <= limit,
    })
}

/// The value of TumSim's trajectory column `name` in `sample` (NaN for a name TumSim does not
/// have, which the flight's finiteness check then reports).
pub(crate) fn col(sample: &Sample, name: &str) -> f64 {
    sample.get(name).unwrap_or(f64::NAN)
}

/// The state handed over: the ECI columns of the free fall's last sample, as they are.
pub(crate) fn inertial_state(end: &Sample) -> InertialState {
    InertialState {
        time_s: col(end, "time_s"),
        position_m: [
            col(end, "eci_x_m"),
            col(end, "eci_y_m"),
            col(end, "eci_z_m"),
        ],
        velocity_m_s: [
            col(end, "eci_vx_m_s"),
            col(end, "eci_vy_m_s"),
            col(end, "eci_vz_m_s"),
        ],
    }
}

/// The hand-off report of the free fall's last sample `end` at `place`.
pub(crate) fn report(
    end: &Sample,
    reason: &str,
    place: &GroundPlace,
    check: &DeploymentCheck,
) -> Handoff {
    let s = inertial_state(end);
    let rates = [
        col(end, "p_deg_s"),
        col(end, "q_deg_s"),
        col(end, "r_deg_s"),
    ];
    let rate = (rates[0] * rates[0] + rates[1] * rates[1] + rates[2] * rates[2]).sqrt();
    let bay = col(end, "bay_flow_angle_deg");
    let bay_flow_angle = limit_check(bay, check.max_bay_flow_angle_deg);
    let rate_check = limit_check(rate, check.max_rate_deg_s);
    Handoff {
        reason: reason.to_string(),
        time_s: s.time_s,
        altitude_m: end.altitude_m(),
        latitude_deg: place.latitude_deg,
        longitude_deg: place.longitude_deg,
        north_m: place.north_m,
        east_m: place.east_m,
        position_eci_m: s.position_m,
        velocity_eci_m_s: s.velocity_m_s,
        speed_m_s: col(end, "speed_m_s"),
        mach: col(end, "mach"),
        dynamic_pressure_pa: col(end, "dynamic_pressure_Pa"),
        bay_flow_angle_deg: bay,
        alpha_total_deg: col(end, "alpha_total_deg"),
        body_rates_deg_s: rates,
        rate_deg_s: rate,
        euler_deg: [
            col(end, "yaw_deg"),
            col(end, "pitch_deg"),
            col(end, "roll_deg"),
        ],
        deployment: DeploymentResult {
            pass: [bay_flow_angle, rate_check]
                .iter()
                .flatten()
                .all(|c| c.pass),
            bay_flow_angle,
            rate: rate_check,
        },
    }
}
