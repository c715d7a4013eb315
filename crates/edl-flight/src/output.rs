//! A flight's outputs: one trajectory through both phases, the events, the summary.
//!
//! - Trajectory ([`FlightOutput::trajectory_columns`], [`FlightOutput::series`],
//!   [`FlightOutput::write_trajectory_csv`]): ParSim's columns (the crate documentation of
//!   edl-parsim), then the 6DOF columns [`SIXDOF_COLUMNS`], then `phase`. The free fall's rows
//!   are TumSim's samples before the hand-off (every `free_fall.output_step_s` from release);
//!   the canopy rows are ParSim's, from the hand-off on (every `integration.output_step_s` from
//!   the hand-off, and at every event). In a free-fall row the ParSim columns that TumSim has
//!   (time, altitude, speed, flight-path angle, heading, Mach, dynamic pressure, latitude,
//!   longitude) are TumSim's, the horizontal and ground speed is |(v_N, v_E)|, the vertical
//!   speed −v_D, north, east and range are placed as ParSim places its rows
//!   ([`edl_parsim::InertialState::place`]); the columns that only ParSim's model computes
//!   (density, forces, deceleration, heat flux, airspeed, wind) are empty there, as the 6DOF
//!   columns are under the canopies (`None` in [`FlightOutput::series`], an empty CSV field).
//!   `phase` is `free_fall_6dof` in the free fall, then ParSim's phase labels.
//! - Events ([`FlightOutput::events`]): `release` and `handoff` from the free fall, then
//!   ParSim's events after its start (`trigger` of the first stage at the hand-off time,
//!   `line_stretch`, `full_open`, ..., `landing`), each with the place and the ECI state.
//! - Summary ([`FlightSummary`], summary.json): everything ParSim's summary has (flattened:
//!   `landing`, `stages`, `envelope_pass`, the maxima, `stats`, `warnings`, ...), a `handoff`
//!   section ([`Handoff`]) and `free_fall` (TumSim's summary of the 6DOF phase). `max_speed`,
//!   `max_mach` and `max_dynamic_pressure_Pa` (with their `_at`) are the maxima over the whole
//!   flight (the larger of the free fall's, found on TumSim's samples, and the canopies'); the
//!   heat flux and load, deceleration, body drag and forces are those of the canopy phases
//!   (TumSim computes none of them); `initial` is ParSim's, at the hand-off.
//!   `flight_pass` = `envelope_pass` and the deployment check's `pass`.

use std::io::Write;

use edl_parsim::{GroundPlace, InertialState, ParSimCase};
use edl_tumsim::Sample;
use serde::Serialize;

use crate::handoff::{Handoff, col, inertial_state};

/// The 6DOF columns of the trajectory (TumSim's; empty under the canopies).
pub const SIXDOF_COLUMNS: [&str; 9] = [
    "yaw_deg",
    "pitch_deg",
    "roll_deg",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "alpha_total_deg",
    "aero_roll_deg",
    "bay_flow_angle_deg",
];

/// The `phase` label of the free-fall rows.
pub const FREE_FALL_PHASE: &str = "free_fall_6dof";

/// The summary of a flight (summary.json; module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FlightSummary {
    /// ParSim's summary of the canopy phases, with the flight's maxima (module docs).
    #[serde(flatten)]
    pub descent: edl_parsim::Summary,
    /// The hand-off.
    pub handoff: Handoff,
    /// The envelopes and the deployment check all passed.
    pub flight_pass: bool,
    /// TumSim's summary of the free fall.
    pub free_fall: edl_tumsim::Summary,
}

/// An event of the flight.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FlightEvent {
    /// `release`, `handoff`, then ParSim's event names.
    pub kind: String,
    /// The stage concerned (empty for release, hand-off and landing).
    pub stage: String,
    /// Time after release \[s\].
    pub time_s: f64,
    /// Altitude \[m\].
    pub altitude_m: f64,
    /// Earth-relative speed \[m/s\].
    pub speed_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure \[Pa\].
    #[serde(rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure_pa: f64,
    /// Where.
    pub place: GroundPlace,
    /// ECI position and velocity \[m, m/s\].
    pub state: [f64; 6],
}

/// The result of a flight ([`crate::run`]).
#[derive(Clone, Debug)]
pub struct FlightOutput {
    /// The 6DOF phase, release to hand-off.
    pub free_fall: edl_tumsim::RunOutput,
    /// The canopy phases, hand-off to landing.
    pub canopies: edl_parsim::RunOutput,
    /// The ParSim case the canopies ran (places the free fall's rows).
    pub(crate) descent_case: ParSimCase,
    pub(crate) summary: FlightSummary,
}

impl FlightOutput {
    /// The summary.
    pub fn summary(&self) -> &FlightSummary {
        &self.summary
    }

    /// The ParSim case the canopy phases ran ([`crate::phases`]).
    pub fn descent_case(&self) -> &ParSimCase {
        &self.descent_case
    }

    /// The hand-off.
    pub fn handoff(&self) -> &Handoff {
        &self.summary.handoff
    }

    /// The free fall's samples in the trajectory: those before the hand-off.
    fn free_rows(&self) -> &[Sample] {
        let t_h = self.summary.handoff.time_s;
        let s = self.free_fall.samples();
        &s[..s.partition_point(|x| x.time_s() < t_h)]
    }

    fn place(&self, s: &Sample) -> GroundPlace {
        inertial_state(s).place(&self.descent_case)
    }

    /// The trajectory's columns (module docs).
    pub fn trajectory_columns(&self) -> Vec<String> {
        let mut c = self.canopies.trajectory_columns();
        c.pop(); // `phase`, last
        c.extend(SIXDOF_COLUMNS.iter().map(|s| s.to_string()));
        c.push("phase".to_string());
        c
    }

    /// A numeric column over the whole flight (`None` entries where a phase has no value;
    /// `None` for `phase` or an unknown name).
    pub fn series(&self, column: &str) -> Option<Vec<Option<f64>>> {
        let free = self.free_rows();
        if SIXDOF_COLUMNS.contains(&column) {
            let n = self.canopies.len();
            let mut v: Vec<Option<f64>> = free.iter().map(|s| Some(col(s, column))).collect();
            v.extend(std::iter::repeat_n(None, n));
            return Some(v);
        }
        let under = self.canopies.series(column)?;
        let mut v: Vec<Option<f64>> = free.iter().map(|s| self.free_value(s, column)).collect();
        v.extend(under.into_iter().map(Some));
        Some(v)
    }

    /// The value of ParSim column `column` in a free-fall row (module docs).
    fn free_value(&self, s: &Sample, column: &str) -> Option<f64> {
        let (vn, ve, vd) = (
            col(s, "velocity_north_m_s"),
            col(s, "velocity_east_m_s"),
            col(s, "velocity_down_m_s"),
        );
        match column {
            "horizontal_speed_m_s" | "ground_speed_m_s" => Some(vn.hypot(ve)),
            "vertical_speed_m_s" => Some(-vd),
            "north_m" => Some(self.place(s).north_m),
            "east_m" => Some(self.place(s).east_m),
            "range_m" => Some(self.place(s).range_m),
            "time_s"
            | "altitude_m"
            | "speed_m_s"
            | "flight_path_angle_deg"
            | "heading_deg"
            | "mach"
            | "dynamic_pressure_Pa"
            | "latitude_deg"
            | "longitude_deg" => s.get(column),
            _ => None,
        }
    }

    /// The `phase` column.
    pub fn phase_labels(&self) -> Vec<&str> {
        let mut v = vec![FREE_FALL_PHASE; self.free_rows().len()];
        v.extend(self.canopies.phase_labels());
        v
    }

    /// Writes the trajectory CSV: a header, one row per sample; an empty field where a phase
    /// has no value; numbers in Rust's shortest round-trip notation.
    pub fn write_trajectory_csv<W: Write>(&self, w: W) -> std::io::Result<()> {
        let columns = self.trajectory_columns();
        let numeric = &columns[..columns.len() - 1];
        let data: Vec<Vec<Option<f64>>> = numeric
            .iter()
            .map(|c| self.series(c).unwrap_or_default())
            .collect();
        let phases = self.phase_labels();
        let mut out = csv::Writer::from_writer(w);
        out.write_record(&columns)?;
        for (i, phase) in phases.iter().enumerate() {
            let mut record: Vec<String> = data
                .iter()
                .map(|c| {
                    c.get(i)
                        .copied()
                        .flatten()
                        .map_or(String::new(), |x| x.to_string())
                })
                .collect();
            record.push(phase.to_string());
            out.write_record(&record)?;
        }
        out.flush()
    }

    /// The events of the flight (module docs).
    pub fn events(&self) -> Vec<FlightEvent> {
        let mut out = Vec::new();
        let free = self.free_fall.events();
        for (kind, e) in [("release", free.first()), ("handoff", free.last())] {
            if let Some(e) = e {
                let s = &e.sample;
                let st = inertial_state(s);
                let (r, v) = (st.position_m, st.velocity_m_s);
                out.push(FlightEvent {
                    kind: kind.to_string(),
                    stage: String::new(),
                    time_s: s.time_s(),
                    altitude_m: s.altitude_m(),
                    speed_m_s: col(s, "speed_m_s"),
                    mach: col(s, "mach"),
                    dynamic_pressure_pa: col(s, "dynamic_pressure_Pa"),
                    place: st.place(&self.descent_case),
                    state: [r[0], r[1], r[2], v[0], v[1], v[2]],
                });
            }
        }
        for e in self.canopies.events().iter().skip(1) {
            let st = InertialState {
                time_s: e.time_s,
                position_m: [e.state[0], e.state[1], e.state[2]],
                velocity_m_s: [e.state[3], e.state[4], e.state[5]],
            };
            out.push(FlightEvent {
                kind: e.kind.clone(),
                stage: e.stage.clone(),
                time_s: e.time_s,
                altitude_m: e.altitude_m,
                speed_m_s: e.speed_m_s,
                mach: e.mach,
                dynamic_pressure_pa: e.dynamic_pressure_pa,
                place: st.place(&self.descent_case),
                state: e.state,
            });
        }
        out
    }

    /// Writes the events CSV: kind, stage, time, altitude, speed, Mach, dynamic pressure,
    /// latitude, longitude, north, east, range and the ECI state.
    pub fn write_events_csv<W: Write>(&self, w: W) -> std::io::Result<()> {
        let mut out = csv::Writer::from_writer(w);
        out.write_record([
            "event",
            "stage",
            "time_s",
            "altitude_m",
            "speed_m_s",
            "mach",
            "dynamic_pressure_Pa",
            "latitude_deg",
            "longitude_deg",
            "north_m",
            "east_m",
            "range_m",
            "eci_x_m",
            "eci_y_m",
            "eci_z_m",
            "eci_vx_m_s",
            "eci_vy_m_s",
            "eci_vz_m_s",
        ])?;
        for e in self.events() {
            let p = &e.place;
            let mut record = vec![e.kind.clone(), e.stage.clone()];
            let numbers = [
                e.time_s,
                e.altitude_m,
                e.speed_m_s,
                e.mach,
                e.dynamic_pressure_pa,
                p.latitude_deg,
                p.longitude_deg,
                p.north_m,
                p.east_m,
                p.range_m,
            ];
            record.extend(numbers.iter().chain(&e.state).map(|x| x.to_string()));
            out.write_record(&record)?;
        }
        out.flush()
    }

    /// A short text report: the hand-off, the deployment check, the canopies, the landing.
    pub fn print_report(&self) -> String {
        use std::fmt::Write as _;
        let s = &self.summary;
        let h = &s.handoff;
        let l = &s.descent.landing;
        let mut r = String::new();
        let _ = writeln!(r, "Flight: {}", s.descent.case_name);
        let _ = writeln!(
            r,
            "  hand-off ({}) at t = {:.3} s, {:.1} m, {:.2} m/s, Mach {:.3}, q {:.1} Pa",
            h.reason, h.time_s, h.altitude_m, h.speed_m_s, h.mach, h.dynamic_pressure_pa
        );
        let _ = writeln!(
            r,
            "  bay-flow angle {:.2} deg, total angle of attack {:.2} deg, |ω| {:.2} deg/s: \
             deployment check {}",
            h.bay_flow_angle_deg,
            h.alpha_total_deg,
            h.rate_deg_s,
            if h.deployment.pass { "pass" } else { "FAIL" }
        );
        for st in &s.descent.stages {
            let _ = writeln!(
                r,
                "  {}: peak load {:.1} N, envelope {}",
                st.name,
                st.peak_force.map_or(0.0, |p| p.force_n),
                if st.envelope.pass { "pass" } else { "FAIL" }
            );
        }
        let _ = writeln!(
            r,
            "  landing at t = {:.2} s, {:.3} m/s, {:.6} N {:.6} E, {:.1} m north, {:.1} m east \
             of the launch site",
            l.time_s, l.speed_m_s, l.latitude_deg, l.longitude_deg, l.north_m, l.east_m
        );
        r
    }
}
