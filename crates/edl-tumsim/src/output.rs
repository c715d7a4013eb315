//! Run output: the trajectory samples, the events, and the summary.
//!
//! Trajectory columns ([`COLUMNS`], in this order): time, geodetic latitude/longitude/altitude,
//! Earth-relative velocity in local NED, speed (Earth-relative), flight-path angle
//! γ = atan2(−v_D, √(v_N² + v_E²)), heading χ = atan2(v_E, v_N) in [0, 360), 3-2-1 Euler angles
//! of the body relative to local NED, body rates with respect to inertial space, total angle
//! of attack and aerodynamic roll angle (air-relative), Mach, dynamic pressure, and the ECI
//! position and velocity, and the bay–flow angle. Angles in degrees.
//!
//! The bay–flow angle (`bay_flow_angle_deg`, in [0, 180]) is the angle between the parachute
//! bay's outward normal n̂ (`bay_normal_body`) and the direction the air flows past the body,
//! f̂ = −v̂_air: 0 when the bay faces straight downstream (into the wake, where a canopy can be
//! extracted), 180 when it faces into the oncoming flow. From the aerodynamic angles,
//! v̂_air = (cos α_t, sin α_t sin φ_A, sin α_t cos φ_A) in body axes, and the angle is
//! atan2(|n̂ × f̂|, n̂ · f̂); for the default n̂ = −x it is α_t. At rest (no airspeed) α_t = 0 is
//! taken, as for the other aerodynamic angles.
//!
//! Dominant oscillation frequency in a window: the samples of the column in the window, with
//! their mean and linear trend removed and a Hann window applied, are Fourier-transformed on
//! a coarse grid (the natural resolution 1/T, up to the Nyquist frequency), then on a fine
//! grid (1/(20 T)) around the largest coarse value; the fine peak is refined by a parabola
//! through it and its neighbours. The mean-crossing count gives an independent estimate,
//! f ≈ crossings / (2 T).

use std::io::Write;

use edl_core::rotation::euler321_from_dcm;
use edl_ode::Stats;
use serde::Serialize;

use crate::model::{Model, State, position, rates, velocity};

/// Trajectory column names, in CSV order.
pub const COLUMNS: [&str; 27] = [
    "time_s",
    "latitude_deg",
    "longitude_deg",
    "altitude_m",
    "velocity_north_m_s",
    "velocity_east_m_s",
    "velocity_down_m_s",
    "speed_m_s",
    "flight_path_angle_deg",
    "heading_deg",
    "yaw_deg",
    "pitch_deg",
    "roll_deg",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "alpha_total_deg",
    "aero_roll_deg",
    "mach",
    "dynamic_pressure_Pa",
    "eci_x_m",
    "eci_y_m",
    "eci_z_m",
    "eci_vx_m_s",
    "eci_vy_m_s",
    "eci_vz_m_s",
    "bay_flow_angle_deg",
];

/// Index of a column in [`COLUMNS`].
pub fn column_index(name: &str) -> Option<usize> {
    COLUMNS.iter().position(|c| *c == name)
}

/// One trajectory sample: the values of [`COLUMNS`], plus the attitude quaternion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Column values, in [`COLUMNS`] order.
    pub values: [f64; 27],
    /// Attitude q_eci_body (w, x, y, z), normalised.
    pub q_eci_body: [f64; 4],
    /// Attitude q_ned_body (w, x, y, z), normalised: body relative to local NED.
    pub q_ned_body: [f64; 4],
}

impl Sample {
    /// Value of a named column.
    pub fn get(&self, column: &str) -> Option<f64> {
        column_index(column).map(|i| self.values[i])
    }
    /// Time \[s\].
    pub fn time_s(&self) -> f64 {
        self.values[0]
    }
    /// Altitude \[m\].
    pub fn altitude_m(&self) -> f64 {
        self.values[3]
    }
}

/// Wraps an angle in degrees into [0, 360).
fn wrap_360(a: f64) -> f64 {
    let w = a.rem_euclid(360.0);
    if w >= 360.0 { 0.0 } else { w }
}

impl Model {
    /// The reported quantities of a state.
    pub(crate) fn sample(&self, t: f64, y: &State) -> Sample {
        let k = self.kinematics(t, y);
        let v_ned = k.v_ned;
        let horizontal = v_ned.x.hypot(v_ned.y);
        let speed = v_ned.norm();
        let fpa = if speed > 0.0 {
            (-v_ned.z).atan2(horizontal).to_degrees()
        } else {
            0.0
        };
        let heading = if horizontal > 0.0 {
            wrap_360(v_ned.y.atan2(v_ned.x).to_degrees())
        } else {
            0.0
        };
        let c_body_ned = k.c_eci_body.transpose() * k.c_ned_eci.transpose();
        let e = euler321_from_dcm(&c_body_ned);
        let w = rates(y);
        let r = position(y);
        let v = velocity(y);
        let q = k.q_eci_body.into_inner();
        let q_ned_body = nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(c_body_ned.transpose()),
        )
        .into_inner();
        let values = [
            t,
            k.geodetic.latitude_rad.to_degrees(),
            k.geodetic.longitude_rad.to_degrees(),
            k.geodetic.height_m,
            v_ned.x,
            v_ned.y,
            v_ned.z,
            speed,
            fpa,
            heading,
            e.yaw_rad.to_degrees(),
            e.pitch_rad.to_degrees(),
            e.roll_rad.to_degrees(),
            w.x.to_degrees(),
            w.y.to_degrees(),
            w.z.to_degrees(),
            k.aero.alpha_total.to_degrees(),
            k.angles.aero_roll_rad.to_degrees(),
            k.aero.mach,
            k.aero.dynamic_pressure,
            r.x,
            r.y,
            r.z,
            v.x,
            v.y,
            v.z,
            bay_flow_angle(&self.bay_normal, &k.angles).to_degrees(),
        ];
        Sample {
            values,
            q_eci_body: [q.w, q.i, q.j, q.k],
            q_ned_body: [q_ned_body.w, q_ned_body.i, q_ned_body.j, q_ned_body.k],
        }
    }
}

/// The angle \[rad\] between the unit bay normal `n` (body axes) and the air flowing past the
/// body, −v̂_air, with v̂_air from the aerodynamic angles (module docs).
pub fn bay_flow_angle(n: &nalgebra::Vector3<f64>, angles: &edl_core::aero::AeroAngles) -> f64 {
    let (sa, ca) = angles.alpha_total_rad.sin_cos();
    let (sr, cr) = angles.aero_roll_rad.sin_cos();
    let flow = -nalgebra::Vector3::new(ca, sa * sr, sa * cr);
    n.cross(&flow).norm().atan2(n.dot(&flow))
}

/// Kind of a recorded event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum EventKind {
    /// The initial state.
    Start,
    /// Falling through a report altitude \[m\].
    AltitudeCrossing {
        /// The altitude \[m\].
        altitude_m: f64,
    },
    /// Ground impact (end of run).
    GroundImpact,
    /// Falling through `stop.stop_altitude_m` (end of run).
    StopAltitude,
    /// Falling through `stop.stop_mach_below` (end of run).
    StopMach,
    /// Falling through `stop.stop_dynamic_pressure_below_Pa` (end of run).
    StopDynamicPressure,
    /// `stop.stop_attitude` held for its time (end of run).
    StopAttitude,
    /// `stop.end_time_s` reached (end of run).
    EndTime,
}

impl EventKind {
    /// Short label for the events CSV.
    pub fn label(&self) -> String {
        match self {
            EventKind::Start => "start".into(),
            EventKind::AltitudeCrossing { altitude_m } => format!("altitude_{altitude_m}_m"),
            EventKind::GroundImpact => "ground_impact".into(),
            EventKind::StopAltitude => "stop_altitude".into(),
            EventKind::StopMach => "stop_mach".into(),
            EventKind::StopDynamicPressure => "stop_dynamic_pressure".into(),
            EventKind::StopAttitude => "stop_attitude".into(),
            EventKind::EndTime => "end_time".into(),
        }
    }
}

/// A recorded event with the state at that time.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// The state.
    pub sample: Sample,
}

/// The attitude and flow state at one instant (summary entries).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateReport {
    /// Time \[s\].
    pub time_s: f64,
    /// Altitude \[m\].
    pub altitude_m: f64,
    /// Geodetic latitude \[deg\].
    pub latitude_deg: f64,
    /// Longitude \[deg\].
    pub longitude_deg: f64,
    /// Earth-relative speed \[m/s\].
    pub speed_m_s: f64,
    /// Earth-relative velocity north, east, down \[m/s\].
    pub velocity_ned_m_s: [f64; 3],
    /// Flight-path angle \[deg\].
    pub flight_path_angle_deg: f64,
    /// Yaw \[deg\].
    pub yaw_deg: f64,
    /// Pitch \[deg\].
    pub pitch_deg: f64,
    /// Roll \[deg\].
    pub roll_deg: f64,
    /// Body rates p, q, r \[deg/s\].
    pub body_rates_deg_s: [f64; 3],
    /// Total angle of attack \[deg\] (0: nose into the flow, 180: base into the flow).
    pub alpha_total_deg: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure \[Pa\].
    pub dynamic_pressure_pa: f64,
    /// Whether the base (aft end, −x) faces away from the flow, i.e. α_t < 90°.
    pub base_faces_away_from_flow: bool,
}

impl StateReport {
    fn from_sample(s: &Sample) -> StateReport {
        let g = |c: &str| s.get(c).unwrap_or(0.0);
        StateReport {
            time_s: g("time_s"),
            altitude_m: g("altitude_m"),
            latitude_deg: g("latitude_deg"),
            longitude_deg: g("longitude_deg"),
            speed_m_s: g("speed_m_s"),
            velocity_ned_m_s: [
                g("velocity_north_m_s"),
                g("velocity_east_m_s"),
                g("velocity_down_m_s"),
            ],
            flight_path_angle_deg: g("flight_path_angle_deg"),
            yaw_deg: g("yaw_deg"),
            pitch_deg: g("pitch_deg"),
            roll_deg: g("roll_deg"),
            body_rates_deg_s: [g("p_deg_s"), g("q_deg_s"), g("r_deg_s")],
            alpha_total_deg: g("alpha_total_deg"),
            mach: g("mach"),
            dynamic_pressure_pa: g("dynamic_pressure_Pa"),
            base_faces_away_from_flow: g("alpha_total_deg") < 90.0,
        }
    }
}

/// The dominant frequency of one column in one time window.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OscillationReport {
    /// Window start \[s\].
    pub start_s: f64,
    /// Window end \[s\].
    pub end_s: f64,
    /// Column analysed.
    pub column: String,
    /// Samples in the window.
    pub samples: usize,
    /// Dominant frequency from the Fourier transform \[Hz\] (0 if the window has < 4 samples or
    /// no oscillation).
    pub dominant_frequency_hz: f64,
    /// Frequency from the mean-crossing count \[Hz\].
    pub crossing_frequency_hz: f64,
    /// Peak-to-peak amplitude of the column in the window (its unit).
    pub peak_to_peak: f64,
}

/// A maximum and when it happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// Time \[s\].
    pub time_s: f64,
    /// Altitude \[m\].
    pub altitude_m: f64,
}

/// Summary of a run (summary.json).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Case name.
    pub name: String,
    /// Why the run ended: `ground_impact`, `stop_altitude`, `stop_mach`,
    /// `stop_dynamic_pressure`, `stop_attitude` or `end_time`.
    pub end_reason: String,
    /// Maximum Earth-relative speed \[m/s\].
    pub max_speed_m_s: Peak,
    /// Maximum Mach number.
    pub max_mach: Peak,
    /// Maximum dynamic pressure \[Pa\].
    pub max_dynamic_pressure_pa: Peak,
    /// Maximum total angle of attack \[deg\].
    pub max_alpha_total_deg: Peak,
    /// Dominant oscillation frequency per requested window.
    pub oscillations: Vec<OscillationReport>,
    /// State when falling through each requested report altitude (in order of time).
    pub altitude_crossings: Vec<StateReport>,
    /// The initial state.
    pub initial: StateReport,
    /// The final state (landing or end).
    pub end: StateReport,
    /// Integrator statistics.
    pub integrator_stats: Stats,
    /// Legal but suspicious features of the case and of the run (see [`edl_core::warning`]).
    pub warnings: Vec<edl_core::warning::Warning>,
}

/// Everything a run produced.
#[derive(Clone, Debug)]
pub struct RunOutput {
    pub(crate) samples: Vec<Sample>,
    pub(crate) events: Vec<Event>,
    pub(crate) summary: Summary,
}

impl RunOutput {
    /// The summary.
    pub fn summary(&self) -> &Summary {
        &self.summary
    }
    /// The trajectory samples (every `output_step_s`, plus the final state).
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }
    /// The events (start, altitude crossings, end).
    pub fn events(&self) -> &[Event] {
        &self.events
    }
    /// The CSV header, in order.
    pub fn trajectory_columns(&self) -> Vec<String> {
        COLUMNS.iter().map(|c| c.to_string()).collect()
    }
    /// Writes the trajectory CSV (header [`COLUMNS`]).
    pub fn write_trajectory_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(w, "{}", COLUMNS.join(","))?;
        for s in &self.samples {
            write_row(&mut w, None, s)?;
        }
        Ok(())
    }
    /// Writes the events CSV: `event` then the trajectory columns.
    pub fn write_events_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(w, "event,{}", COLUMNS.join(","))?;
        for e in &self.events {
            write_row(&mut w, Some(&e.kind.label()), &e.sample)?;
        }
        Ok(())
    }
    /// A numeric trajectory column, for plots.
    pub fn series(&self, column: &str) -> Option<Vec<f64>> {
        let i = column_index(column)?;
        Some(self.samples.iter().map(|s| s.values[i]).collect())
    }
    /// A short human-readable summary.
    pub fn print_report(&self) -> String {
        let s = &self.summary;
        let mut out = String::new();
        use std::fmt::Write as _;
        let _ = writeln!(out, "TumSim: {}", s.name);
        let _ = writeln!(
            out,
            "  end: {} at t = {:.3} s, altitude {:.2} m, speed {:.2} m/s, lat {:.6}°, lon {:.6}°",
            s.end_reason,
            s.end.time_s,
            s.end.altitude_m,
            s.end.speed_m_s,
            s.end.latitude_deg,
            s.end.longitude_deg
        );
        let _ = writeln!(
            out,
            "  max speed {:.1} m/s (t = {:.1} s), max Mach {:.2}, max q̄ {:.0} Pa (t = {:.1} s, {:.0} m), max α_t {:.1}°",
            s.max_speed_m_s.value,
            s.max_speed_m_s.time_s,
            s.max_mach.value,
            s.max_dynamic_pressure_pa.value,
            s.max_dynamic_pressure_pa.time_s,
            s.max_dynamic_pressure_pa.altitude_m,
            s.max_alpha_total_deg.value
        );
        for o in &s.oscillations {
            let _ = writeln!(
                out,
                "  oscillation of {} in {}-{} s: {:.4} Hz (crossings {:.4} Hz), peak-to-peak {:.2}",
                o.column,
                o.start_s,
                o.end_s,
                o.dominant_frequency_hz,
                o.crossing_frequency_hz,
                o.peak_to_peak
            );
        }
        for c in &s.altitude_crossings {
            let _ = writeln!(
                out,
                "  at {:.0} m (t = {:.2} s): pitch {:.1}°, α_t {:.1}°, speed {:.1} m/s, Mach {:.2}, base {} the flow",
                c.altitude_m,
                c.time_s,
                c.pitch_deg,
                c.alpha_total_deg,
                c.speed_m_s,
                c.mach,
                if c.base_faces_away_from_flow {
                    "faces away from"
                } else {
                    "faces into"
                }
            );
        }
        let _ = writeln!(
            out,
            "  {} steps ({} rejected), {} RHS evaluations",
            s.integrator_stats.accepted_steps,
            s.integrator_stats.rejected_steps,
            s.integrator_stats.rhs_evaluations
        );
        out
    }
}

fn write_row<W: Write>(w: &mut W, label: Option<&str>, s: &Sample) -> std::io::Result<()> {
    let mut line = String::with_capacity(26 * 20);
    if let Some(l) = label {
        line.push_str(l);
        line.push(',');
    }
    for (k, v) in s.values.iter().enumerate() {
        if k > 0 {
            line.push(',');
        }
        line.push_str(&format!("{v}"));
    }
    writeln!(w, "{line}")
}

/// Builds the summary from the samples and events.
pub(crate) fn summarize(
    name: &str,
    samples: &[Sample],
    events: &[Event],
    windows: &[crate::case::OscillationWindow],
    stats: Stats,
) -> Summary {
    let peak = |col: &str| -> Peak {
        let i = column_index(col).unwrap_or(0);
        let mut best = Peak {
            value: f64::NEG_INFINITY,
            time_s: 0.0,
            altitude_m: 0.0,
        };
        for s in samples.iter().chain(events.iter().map(|e| &e.sample)) {
            if s.values[i] > best.value {
                best = Peak {
                    value: s.values[i],
                    time_s: s.time_s(),
                    altitude_m: s.altitude_m(),
                };
            }
        }
        if !best.value.is_finite() {
            best.value = 0.0;
        }
        best
    };
    let oscillations = windows
        .iter()
        .map(|w| {
            let i = column_index(&w.column).unwrap_or(0);
            let pts: Vec<(f64, f64)> = samples
                .iter()
                .filter(|s| s.time_s() >= w.start_s - 1e-9 && s.time_s() <= w.end_s + 1e-9)
                .map(|s| (s.time_s(), s.values[i]))
                .collect();
            let (f_dft, f_cross, p2p) = dominant_frequency(&pts);
            OscillationReport {
                start_s: w.start_s,
                end_s: w.end_s,
                column: w.column.clone(),
                samples: pts.len(),
                dominant_frequency_hz: f_dft,
                crossing_frequency_hz: f_cross,
                peak_to_peak: p2p,
            }
        })
        .collect();
    let altitude_crossings = events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::AltitudeCrossing { .. }))
        .map(|e| StateReport::from_sample(&e.sample))
        .collect();
    let first = samples.first().copied();
    let last = events
        .last()
        .map(|e| e.sample)
        .or_else(|| samples.last().copied());
    let end_reason = events
        .last()
        .map(|e| e.kind.label())
        .unwrap_or_else(|| "end_time".into());
    let empty = Sample {
        values: [0.0; 27],
        q_eci_body: [1.0, 0.0, 0.0, 0.0],
        q_ned_body: [1.0, 0.0, 0.0, 0.0],
    };
    Summary {
        name: name.to_string(),
        end_reason,
        max_speed_m_s: peak("speed_m_s"),
        max_mach: peak("mach"),
        max_dynamic_pressure_pa: peak("dynamic_pressure_Pa"),
        max_alpha_total_deg: peak("alpha_total_deg"),
        oscillations,
        altitude_crossings,
        initial: StateReport::from_sample(&first.unwrap_or(empty)),
        end: StateReport::from_sample(&last.unwrap_or(empty)),
        integrator_stats: stats,
        warnings: Vec::new(),
    }
}

/// Dominant frequency of uniformly sampled points (t, x): (DFT peak, mean-crossing estimate,
/// peak-to-peak). See the module documentation.
pub fn dominant_frequency(pts: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = pts.len();
    if n < 4 {
        return (0.0, 0.0, 0.0);
    }
    let t0 = pts[0].0;
    let span = pts[n - 1].0 - t0;
    if span <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let (min, max) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    // Least-squares linear detrend.
    let nf = n as f64;
    let mt = pts.iter().map(|p| p.0 - t0).sum::<f64>() / nf;
    let mx = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let stt: f64 = pts.iter().map(|p| (p.0 - t0 - mt).powi(2)).sum();
    let stx: f64 = pts.iter().map(|p| (p.0 - t0 - mt) * (p.1 - mx)).sum();
    let slope = if stt > 0.0 { stx / stt } else { 0.0 };
    let x: Vec<f64> = pts
        .iter()
        .map(|p| p.1 - mx - slope * (p.0 - t0 - mt))
        .collect();
    // Mean crossings.
    let crossings = x
        .windows(2)
        .filter(|w| (w[0] < 0.0 && w[1] >= 0.0) || (w[0] > 0.0 && w[1] <= 0.0))
        .count();
    let f_cross = crossings as f64 / (2.0 * span);
    if x.iter().all(|v| v.abs() < 1e-12 * (1.0 + mx.abs())) {
        return (0.0, f_cross, max - min);
    }
    let dt = span / (nf - 1.0);
    let nyquist = 0.5 / dt;
    let hann: Vec<f64> = (0..n)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / (nf - 1.0)).cos())
        .collect();
    // |Σ x_k h_k e^{-i ω t_k}|² with the phase advanced by a complex rotation per sample
    // (uniform sampling assumed).
    let power = |f: f64| -> f64 {
        let (sd, cd) = (2.0 * std::f64::consts::PI * f * dt).sin_cos();
        let (mut pc, mut ps) = (1.0f64, 0.0f64);
        let (mut re, mut im) = (0.0, 0.0);
        for k in 0..n {
            let v = x[k] * hann[k];
            re += v * pc;
            im += v * ps;
            let npc = pc * cd - ps * sd;
            ps = ps * cd + pc * sd;
            pc = npc;
        }
        re * re + im * im
    };
    // Coarse scan at the natural resolution 1/T, then a fine scan around the best bin.
    let coarse = 1.0 / span;
    let m = ((nyquist / coarse).floor() as usize).max(2);
    let mut best = (1usize, f64::NEG_INFINITY);
    for j in 1..=m {
        let p = power(j as f64 * coarse);
        if p > best.1 {
            best = (j, p);
        }
    }
    let df = 1.0 / (20.0 * span);
    let lo = (best.0 as f64 - 1.0) * coarse;
    let steps = (2.0 * coarse / df).round() as usize;
    let mut fine = Vec::with_capacity(steps + 1);
    for j in 0..=steps {
        let f = (lo + j as f64 * df).max(0.0);
        fine.push((f, power(f)));
    }
    let (jb, _) = fine
        .iter()
        .enumerate()
        .fold((0usize, f64::NEG_INFINITY), |acc, (j, (_, p))| {
            if *p > acc.1 { (j, *p) } else { acc }
        });
    let mut f = fine[jb].0;
    if jb > 0 && jb + 1 < fine.len() {
        let (a, b, c) = (fine[jb - 1].1, fine[jb].1, fine[jb + 1].1);
        let denom = a - 2.0 * b + c;
        if denom != 0.0 {
            f += 0.5 * (a - c) / denom * df;
        }
    }
    (f.max(0.0), f_cross, max - min)
}

#[cfg(test)]
mod tests {
    use super::dominant_frequency;

    #[test]
    fn dominant_frequency_of_a_sampled_sine() {
        for f in [0.04, 0.1, 0.66, 2.3] {
            let pts: Vec<(f64, f64)> = (0..=300)
                .map(|i| {
                    let t = 100.0 + 0.1 * i as f64;
                    (
                        t,
                        5.0 + 0.2 * t + 3.0 * (2.0 * std::f64::consts::PI * f * t + 0.4).sin(),
                    )
                })
                .collect();
            let (fd, fc, p2p) = dominant_frequency(&pts);
            // A 30 s window resolves 1/30 Hz; the peak refinement is much finer for f ≫ 1/T.
            let tol = if f < 0.1 { 0.01 } else { 0.002 * f.max(1.0) };
            assert!((fd - f).abs() < tol, "{f}: DFT gives {fd}");
            if f >= 0.1 {
                assert!((fc - f).abs() < 0.05 * f + 0.02, "{f}: crossings give {fc}");
            }
            assert!(p2p > 5.9);
        }
        assert_eq!(
            dominant_frequency(&[(0.0, 1.0), (0.1, 1.0)]),
            (0.0, 0.0, 0.0)
        );
        let flat: Vec<(f64, f64)> = (0..50).map(|i| (i as f64 * 0.1, 2.0)).collect();
        assert_eq!(dominant_frequency(&flat).0, 0.0);
    }
}
