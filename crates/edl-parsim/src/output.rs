//! Run results: [`RunOutput`] (trajectory, events, summary), the [`Summary`] written to
//! `summary.json`, CSV writers and the short text report.

use std::io::Write;

use serde::Serialize;

/// Most rows of one run's output grid (`integration.max_time_s / integration.output_step_s`),
/// the trajectory's size budget that validation checks before a run starts.
pub const MAX_OUTPUT_GRID_ROWS: usize = 2_000_000;

/// Most trajectory rows of one run: the output grid plus the rows at events (at most a few per
/// stage, and at most [`crate::MAX_STAGES`] stages), about 100 MB of recorded states. The
/// recorder reserves at most 200 000 rows up front and a run that reaches the limit fails with
/// [`crate::SimError::OutputTooLarge`] instead of growing further.
pub const MAX_TRAJECTORY_SAMPLES: usize = MAX_OUTPUT_GRID_ROWS + 10_000;

/// Most parachute stages of one case.
pub const MAX_STAGES: usize = 100;

/// A state at a moment of interest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StateAt {
    /// Time \[s\].
    pub time_s: f64,
    /// Altitude \[m\].
    pub altitude_m: f64,
    /// Range \[m\].
    pub range_m: f64,
    /// Speed \[m/s\].
    pub speed_m_s: f64,
    /// Flight-path angle \[deg\] (negative descending).
    pub flight_path_angle_deg: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure \[Pa\].
    #[serde(rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure_pa: f64,
    /// Geodetic latitude \[deg\].
    pub latitude_deg: f64,
    /// Longitude \[deg\], (−180, 180].
    pub longitude_deg: f64,
    /// North of the launch site \[m\] (azimuthal equidistant, crate documentation).
    pub north_m: f64,
    /// East of the launch site \[m\].
    pub east_m: f64,
}

/// A maximum of the speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MaxSpeed {
    /// Speed \[m/s\].
    pub speed_m_s: f64,
    /// When \[s\].
    pub time_s: f64,
    /// Where \[m\].
    pub altitude_m: f64,
}

/// Where and when a maximum occurs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct At {
    /// When \[s\].
    pub time_s: f64,
    /// Where \[m\].
    pub altitude_m: f64,
}

/// The landing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Landing {
    /// Time of ground contact \[s\].
    pub time_s: f64,
    /// Speed at ground contact \[m/s\].
    pub speed_m_s: f64,
    /// Ground range \[m\].
    pub range_m: f64,
    /// Vertical speed (positive up) \[m/s\].
    pub vertical_speed_m_s: f64,
    /// Horizontal speed \[m/s\].
    pub horizontal_speed_m_s: f64,
    /// Flight-path angle \[deg\].
    pub flight_path_angle_deg: f64,
    /// Airspeed at ground contact \[m/s\].
    pub airspeed_m_s: f64,
    /// Geodetic latitude of the landing point \[deg\].
    pub latitude_deg: f64,
    /// Longitude of the landing point \[deg\], (−180, 180].
    pub longitude_deg: f64,
    /// North of the launch site \[m\].
    pub north_m: f64,
    /// East of the launch site \[m\].
    pub east_m: f64,
    /// Distance from the launch site along the surface (the geodesic) \[m\].
    pub drift_m: f64,
    /// Azimuth of the landing point from the launch site, clockwise from north \[deg\],
    /// [0, 360).
    pub bearing_deg: f64,
}

/// The initial conditions as run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct InitialSummary {
    /// Time \[s\].
    pub time_s: f64,
    /// Altitude \[m\].
    pub altitude_m: f64,
    /// Range \[m\].
    pub range_m: f64,
    /// Speed \[m/s\].
    pub speed_m_s: f64,
    /// Flight-path angle \[deg\].
    pub flight_path_angle_deg: f64,
    /// Mass \[kg\] of this run.
    pub mass_kg: f64,
}

/// A peak force.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PeakForce {
    /// Force \[N\].
    #[serde(rename = "force_N")]
    pub force_n: f64,
    /// When \[s\].
    pub time_s: f64,
    /// Where \[m\].
    pub altitude_m: f64,
}

/// The peak load of one transition of a reefed stage ([`crate::reefing`]): the opening or
/// a disreef, from its start to the next transition's start (or the release, the landing).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OpeningPeak {
    /// Which transition: `opening`, `disreef_1`, `disreef_2`, …
    pub name: String,
    /// When it started (line stretch, the disreef) \[s\].
    pub start_time_s: f64,
    /// Its inflation or fill time \[s\] (0 for `Instant`).
    pub inflation_time_s: f64,
    /// Peak reported force \[N\].
    #[serde(rename = "force_N")]
    pub force_n: f64,
    /// When \[s\].
    pub time_s: f64,
    /// Where \[m\].
    pub altitude_m: f64,
    /// The peak against the stage's `envelope.max_force_N`.
    pub max_force: Option<LimitCheck>,
}

/// An upper-limit check: pass when value ≤ limit; margin = 1 − value/limit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LimitCheck {
    /// The value checked.
    pub value: f64,
    /// The limit.
    pub limit: f64,
    /// 1 − value/limit (negative when failing).
    pub margin: f64,
    /// value ≤ limit.
    pub pass: bool,
}

/// A range check: pass when min ≤ value ≤ max; margin = min(value/min − 1, 1 − value/max)
/// (the relative distance to the nearer bound; negative when outside; `value/min − 1` is
/// omitted for min = 0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RangeCheck {
    /// The value checked.
    pub value: f64,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Relative distance to the nearer bound.
    pub margin: f64,
    /// Inside the range.
    pub pass: bool,
}

/// A stage's envelope result.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EnvelopeResult {
    /// Every check passed (and the stage deployed).
    pub pass: bool,
    /// Peak reported force against `max_force_N`.
    pub max_force: Option<LimitCheck>,
    /// Dynamic pressure at line stretch against its range.
    pub dynamic_pressure: Option<RangeCheck>,
    /// Mach number at line stretch against its range.
    pub mach: Option<RangeCheck>,
}

/// One stage's results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageSummary {
    /// Stage name.
    pub name: String,
    /// Whether the stage was triggered before landing.
    pub deployed: bool,
    /// State at the trigger (deployment command); `None` if never deployed.
    pub deploy: Option<StateAt>,
    /// A barometric trigger's filtered reading at the sample that fired it \[m\] (absent for
    /// the other triggers; [`crate::sensor`]): beside `deploy.altitude_m`, the sensor's error.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trigger_sensor_altitude_m: Option<f64>,
    /// State at line stretch.
    pub line_stretch: Option<StateAt>,
    /// State at full open (end of inflation / fill).
    pub full_open: Option<StateAt>,
    /// Suspension line length from the case \[m\] (the unstretched length of elastic lines
    /// with a `deployment`; else not used by the dynamics).
    pub line_length_m: Option<f64>,
    /// Inflation or fill time of the opening from line stretch \[s\] (a reefed stage's
    /// later transitions: `peaks[].inflation_time_s`).
    pub inflation_time_s: Option<f64>,
    /// Time of release by the next stage \[s\].
    pub released_time_s: Option<f64>,
    /// Peak reported load (of a reefed stage: the largest of `peaks`).
    pub peak_force: Option<PeakForce>,
    /// A reefed stage's peak load of each transition reached, in order (absent without
    /// reefing).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub peaks: Vec<OpeningPeak>,
    /// A stage on elastic lines ([`crate::deployment`]): its snatch load, the first maximum of
    /// the line tension after line stretch (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub snatch_force: Option<PeakForce>,
    /// A stage on elastic lines: its largest later tension maximum while the lines are
    /// elastic, the inflation peak (absent without one). After a snatch the canopy may
    /// rebound and the lines go slack; the catch that follows, while the canopy inflates, is
    /// such a later maximum and may be the largest (SuperMax on aramid lines).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inflation_peak_force: Option<PeakForce>,
    /// A stage on elastic lines: when it returned to the rigid model \[s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lines_rigid_time_s: Option<f64>,
    /// Steady drag of the canopy at full open, q·C_D·S0 \[N\] (for the opening-load factor).
    pub steady_force_at_full_open_n: Option<f64>,
    /// Envelope checks.
    pub envelope: EnvelopeResult,
}

/// Results of a run with the mass changed by the margin.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MassVariant {
    /// Mass factor (1 − margin or 1 + margin).
    pub mass_factor: f64,
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// The run's summary.
    pub summary: Summary,
}

/// Integration statistics of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RunStats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Phases integrated.
    pub phases: u64,
    /// Jacobian evaluations (the phases on elastic lines, by Bdf).
    pub jacobian_evaluations: u64,
    /// LU factorisations of Bdf's Newton matrix.
    pub lu_decompositions: u64,
    /// Steps (accepted and rejected) of the phases on elastic lines.
    pub elastic_steps: u64,
}

/// The summary of a run (`summary.json`). Key names are fixed for scripts (issue 4).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Case name.
    pub case_name: String,
    /// Initial conditions.
    pub initial: InitialSummary,
    /// Landing.
    pub landing: Landing,
    /// Maximum speed.
    pub max_speed: MaxSpeed,
    /// Maximum Mach number.
    pub max_mach: f64,
    /// When and where.
    pub max_mach_at: At,
    /// Maximum dynamic pressure \[Pa\].
    #[serde(rename = "max_dynamic_pressure_Pa")]
    pub max_dynamic_pressure_pa: f64,
    /// When and where.
    pub max_dynamic_pressure_at: At,
    /// Maximum Sutton–Graves stagnation heat flux \[W/m²\].
    #[serde(rename = "max_heat_flux_W_m2")]
    pub max_heat_flux_w_m2: f64,
    /// When and where.
    pub max_heat_flux_at: At,
    /// Integrated stagnation heat load \[J/m²\].
    #[serde(rename = "heat_load_J_m2")]
    pub heat_load_j_m2: f64,
    /// Maximum deceleration, total aerodynamic (reported) force / (m·g0) \[g\].
    pub max_deceleration_g: f64,
    /// When and where.
    pub max_deceleration_at: At,
    /// Maximum body drag \[N\].
    #[serde(rename = "max_body_drag_N")]
    pub max_body_drag_n: f64,
    /// Maximum total force (body + reported canopy loads) \[N\].
    #[serde(rename = "max_total_force_N")]
    pub max_total_force_n: f64,
    /// Stages in deployment order.
    pub stages: Vec<StageSummary>,
    /// Every stage deployed and passed its envelope.
    pub envelope_pass: bool,
    /// Integration statistics.
    pub stats: RunStats,
    /// Runs with the mass at (1 ± mass_margin) (empty without a margin).
    pub mass_variants: Vec<MassVariant>,
    /// Legal but suspicious features of the case and of the run (see [`edl_core::warning`]).
    pub warnings: Vec<edl_core::warning::Warning>,
}

/// One trajectory row (SI): the derived quantities, the range and the phase index.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Row {
    pub d: crate::model::Diag,
    pub range: f64,
    pub phase: u32,
    pub lines: crate::elastic::LineState,
}

/// An event with the full state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Event {
    /// Event name: `release`, `trigger`, `line_stretch`, `full_open`, `overinflation_end`,
    /// `released`, `landing`.
    pub kind: String,
    /// The stage concerned (empty for release and landing).
    pub stage: String,
    /// Time \[s\].
    pub time_s: f64,
    /// Altitude \[m\].
    pub altitude_m: f64,
    /// Range \[m\].
    pub range_m: f64,
    /// Speed \[m/s\].
    pub speed_m_s: f64,
    /// Horizontal speed \[m/s\].
    pub horizontal_speed_m_s: f64,
    /// Vertical speed (positive up) \[m/s\].
    pub vertical_speed_m_s: f64,
    /// Flight-path angle \[deg\].
    pub flight_path_angle_deg: f64,
    /// Mach.
    pub mach: f64,
    /// Dynamic pressure \[Pa\].
    #[serde(rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure_pa: f64,
    /// Density \[kg/m³\].
    pub density_kg_m3: f64,
    /// Airspeed \[m/s\].
    pub airspeed_m_s: f64,
    /// Geodetic latitude \[deg\].
    pub latitude_deg: f64,
    /// Longitude \[deg\].
    pub longitude_deg: f64,
    /// North of the launch site \[m\].
    pub north_m: f64,
    /// East of the launch site \[m\].
    pub east_m: f64,
    /// State vector: ECI position x, y, z and inertial velocity v_x, v_y, v_z [m, m/s] (ENU
    /// at the origin for the flat planet).
    pub state: [f64; 6],
}

/// The result of [`crate::run`].
///
/// The run records the state at every output time and event; the trajectory columns are
/// derived from it when first asked for (`series`, `write_trajectory_csv`, ...), so that a run
/// whose trajectory is never read (a study) does not pay for it.
#[derive(Clone, Debug)]
pub struct RunOutput {
    pub(crate) case: crate::case::ParSimCase,
    pub(crate) stage_names: Vec<String>,
    pub(crate) raw: Vec<crate::model::RawRow>,
    pub(crate) configs: Vec<crate::model::PhaseConfig>,
    /// The canopy's states of the rows on elastic lines.
    pub(crate) canopy_rows: Vec<[f64; 6]>,
    /// The atmosphere and wind of the run, for deriving the trajectory columns.
    pub(crate) air: crate::model::Air,
    pub(crate) table: std::sync::OnceLock<(Vec<Row>, Vec<f64>)>,
    pub(crate) phases: Vec<String>,
    pub(crate) events: Vec<Event>,
    pub(crate) summary: Summary,
}

/// The fixed trajectory columns before the per-stage force columns.
const HEAD: [&str; 11] = [
    "time_s",
    "altitude_m",
    "range_m",
    "speed_m_s",
    "horizontal_speed_m_s",
    "vertical_speed_m_s",
    "flight_path_angle_deg",
    "mach",
    "dynamic_pressure_Pa",
    "density_kg_m3",
    "body_drag_N",
];
const TAIL: [&str; 3] = ["total_force_N", "deceleration_g", "heat_flux_W_m2"];
/// The columns of the 3-D model, after [`TAIL`] and before `phase`.
const PLACE: [&str; 9] = [
    "latitude_deg",
    "longitude_deg",
    "north_m",
    "east_m",
    "ground_speed_m_s",
    "airspeed_m_s",
    "heading_deg",
    "wind_north_m_s",
    "wind_east_m_s",
];

/// The columns of a case with a stage on elastic lines ([`crate::deployment`]), after
/// [`PLACE`]: outside the phases on elastic lines the canopy moves with the body (its columns
/// are the body's) and the lines report no tension or strain (the stage's load is in
/// `force_<stage>_N`).
const LINES: [&str; 5] = [
    "line_tension_N",
    "line_strain",
    "canopy_altitude_m",
    "canopy_speed_m_s",
    "canopy_vertical_speed_m_s",
];

impl Row {
    fn lines(&self) -> [f64; 5] {
        let l = &self.lines;
        [
            l.tension_n,
            l.strain,
            l.canopy_altitude_m,
            l.canopy_speed_m_s,
            l.canopy_vertical_speed_m_s,
        ]
    }

    fn head(&self) -> [f64; 11] {
        let d = &self.d;
        [
            d.t,
            d.altitude,
            self.range,
            d.speed,
            d.v_h,
            d.v_v,
            d.fpa_deg,
            d.mach,
            d.q,
            d.rho,
            d.body_drag,
        ]
    }

    fn tail(&self) -> [f64; 3] {
        [self.d.total_force, self.d.decel_g, self.d.heat_flux]
    }

    fn place(&self) -> [f64; 9] {
        let d = &self.d;
        [
            d.place.latitude_deg,
            d.place.longitude_deg,
            d.place.north,
            d.place.east,
            d.v_h,
            d.airspeed,
            d.heading_deg,
            d.wind_north,
            d.wind_east,
        ]
    }
}

/// The last line of defence of "no non-finite number in any output": the run checks every
/// accepted step's values and every row's state, so a derived column that is still NaN or
/// infinite is refused here (an `InvalidData` error naming the column and the time) rather
/// than written.
#[cold]
fn non_finite_error(column: &str, t: f64) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!(
            "non-finite {column} at t = {} s: the trajectory is not written",
            edl_core::limits::format_number(t)
        ),
    )
}

/// The numbers of a row in the order of the columns (the line columns when `lines`).
fn row_values<'r>(r: &'r Row, loads: &'r [f64], lines: bool) -> impl Iterator<Item = f64> + 'r {
    let n_lines = if lines { LINES.len() } else { 0 };
    r.head()
        .into_iter()
        .chain(loads.iter().copied())
        .chain(r.tail())
        .chain(r.place())
        .chain(r.lines().into_iter().take(n_lines))
}

/// `Err` if a value of the row is not finite.
#[inline]
fn non_finite_row(r: &Row, loads: &[f64], columns: &[String], lines: bool) -> std::io::Result<()> {
    for (k, v) in row_values(r, loads, lines).enumerate() {
        if !v.is_finite() {
            let name = columns.get(k).map_or("value", String::as_str);
            return Err(non_finite_error(name, r.d.t));
        }
    }
    Ok(())
}

/// The columns of events.csv after `event`, `stage` and the trajectory's first ten ([`HEAD`]
/// up to `density_kg_m3`): the airspeed, the place, and the state vector (ECI position and
/// velocity).
const EVENT_TAIL: [&str; 11] = [
    "airspeed_m_s",
    "latitude_deg",
    "longitude_deg",
    "north_m",
    "east_m",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
];

/// One number as a field of the current record, in `Display` notation (the shortest string
/// that reads back to the same `f64`, never an exponent), through the reused buffer `cell`.
fn write_number<W: Write>(w: &mut csv::Writer<W>, cell: &mut String, v: f64) -> csv::Result<()> {
    use std::fmt::Write as _;
    cell.clear();
    // Writing into a String cannot fail.
    let _ = write!(cell, "{v}");
    w.write_field(cell.as_bytes())
}

impl RunOutput {
    /// Rows and stage loads (`stage_names.len()` per row), derived on first use.
    fn table(&self) -> (&[Row], &[f64]) {
        let (rows, loads) = self.table.get_or_init(|| {
            crate::sim::materialize(
                &self.case,
                &self.air,
                self.case.body.mass_kg,
                &self.configs,
                &self.raw,
                &self.canopy_rows,
            )
        });
        (rows, loads)
    }

    /// The summary.
    pub fn summary(&self) -> &Summary {
        &self.summary
    }

    /// The events in time order, with the full state.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Whether the trajectory has the line columns (a stage on elastic lines).
    fn has_lines(&self) -> bool {
        self.case.stages.iter().any(|s| s.deployment.is_some())
    }

    /// Number of trajectory rows.
    pub fn len(&self) -> usize {
        self.raw.len()
    }

    /// Whether the trajectory is empty (never, for a finished run).
    pub fn is_empty(&self) -> bool {
        self.raw.is_empty()
    }

    /// The trajectory CSV header, in order: time_s, altitude_m, range_m, speed_m_s,
    /// horizontal_speed_m_s, vertical_speed_m_s, flight_path_angle_deg, mach,
    /// dynamic_pressure_Pa, density_kg_m3, body_drag_N, `force_<stage>_N` per stage,
    /// total_force_N, deceleration_g, heat_flux_W_m2, latitude_deg, longitude_deg, north_m,
    /// east_m, ground_speed_m_s, airspeed_m_s, heading_deg, wind_north_m_s, wind_east_m_s,
    /// with a stage on elastic lines line_tension_N, line_strain, canopy_altitude_m,
    /// canopy_speed_m_s, canopy_vertical_speed_m_s, then phase.
    pub fn trajectory_columns(&self) -> Vec<String> {
        let mut c: Vec<String> = HEAD.iter().map(|s| s.to_string()).collect();
        for n in &self.stage_names {
            c.push(format!("force_{n}_N"));
        }
        c.extend(TAIL.iter().chain(&PLACE).map(|s| s.to_string()));
        if self.has_lines() {
            c.extend(LINES.iter().map(|s| s.to_string()));
        }
        c.push("phase".to_string());
        c
    }

    /// A numeric trajectory column by name (`None` for `phase` or an unknown name).
    pub fn series(&self, column: &str) -> Option<Vec<f64>> {
        let (rows, loads) = self.table();
        if let Some(i) = HEAD.iter().position(|&c| c == column) {
            return Some(rows.iter().map(|r| r.head()[i]).collect());
        }
        let n = self.stage_names.len();
        if let Some(k) = self
            .stage_names
            .iter()
            .position(|s| format!("force_{s}_N") == column)
        {
            return Some((0..rows.len()).map(|i| loads[i * n + k]).collect());
        }
        if let Some(i) = TAIL.iter().position(|&c| c == column) {
            return Some(rows.iter().map(|r| r.tail()[i]).collect());
        }
        if let Some(i) = PLACE.iter().position(|&c| c == column) {
            return Some(rows.iter().map(|r| r.place()[i]).collect());
        }
        let i = LINES
            .iter()
            .position(|&c| c == column)
            .filter(|_| self.has_lines())?;
        Some(rows.iter().map(|r| r.lines()[i]).collect())
    }

    /// The `phase` column.
    pub fn phase_labels(&self) -> Vec<&str> {
        self.raw
            .iter()
            .map(|r| self.phases[r.phase as usize].as_str())
            .collect()
    }

    /// Writes the trajectory CSV (header + one row per sample and event) with the csv crate:
    /// numbers in Rust's shortest round-trip notation (`Display` of `f64`), a column name or
    /// phase label with a comma, quote or line break quoted (RFC 4180).
    pub fn write_trajectory_csv<W: Write>(&self, w: W) -> std::io::Result<()> {
        let columns = self.trajectory_columns();
        let n = self.stage_names.len();
        let (rows, loads) = self.table();
        let lines = self.has_lines();
        // Checked before the first byte is written: no partial file.
        for (i, r) in rows.iter().enumerate() {
            non_finite_row(r, &loads[i * n..(i + 1) * n], &columns, lines)?;
        }
        let mut w = csv::Writer::from_writer(w);
        let mut cell = String::new();
        w.write_record(&columns)?;
        for (i, r) in rows.iter().enumerate() {
            for v in row_values(r, &loads[i * n..(i + 1) * n], lines) {
                write_number(&mut w, &mut cell, v)?;
            }
            w.write_record([&self.phases[r.phase as usize]])?;
        }
        w.flush()
    }

    /// Writes the events CSV: kind, stage, then the state (as [`Self::write_trajectory_csv`]).
    pub fn write_events_csv<W: Write>(&self, w: W) -> std::io::Result<()> {
        let mut w = csv::Writer::from_writer(w);
        let mut cell = String::new();
        let header = ["event", "stage"]
            .into_iter()
            .chain(HEAD[..10].iter().copied())
            .chain(EVENT_TAIL);
        w.write_record(header)?;
        for e in &self.events {
            w.write_field(&e.kind)?;
            w.write_field(&e.stage)?;
            let state = [
                e.time_s,
                e.altitude_m,
                e.range_m,
                e.speed_m_s,
                e.horizontal_speed_m_s,
                e.vertical_speed_m_s,
                e.flight_path_angle_deg,
                e.mach,
                e.dynamic_pressure_pa,
                e.density_kg_m3,
                e.airspeed_m_s,
                e.latitude_deg,
                e.longitude_deg,
                e.north_m,
                e.east_m,
            ];
            for v in state.into_iter().chain(e.state) {
                write_number(&mut w, &mut cell, v)?;
            }
            w.write_record(None::<&[u8]>)?;
        }
        w.flush()
    }

    /// A short human summary: deployments, peak loads against limits, landing.
    pub fn print_report(&self) -> String {
        let s = &self.summary;
        let mut o = String::new();
        use std::fmt::Write as _;
        let _ = writeln!(
            o,
            "{}: max speed {:.1} m/s at t = {:.1} s ({:.0} m), max Mach {:.2}, max q {:.0} Pa, max heat flux {:.3e} W/m2",
            if s.case_name.is_empty() {
                "run"
            } else {
                &s.case_name
            },
            s.max_speed.speed_m_s,
            s.max_speed.time_s,
            s.max_speed.altitude_m,
            s.max_mach,
            s.max_dynamic_pressure_pa,
            s.max_heat_flux_w_m2
        );
        for st in &s.stages {
            match (&st.deploy, &st.peak_force) {
                (Some(d), peak) => {
                    let _ = write!(
                        o,
                        "  {}: deployed t = {:.2} s at {:.0} m, {:.1} m/s, Mach {:.3}, q {:.0} Pa",
                        st.name, d.time_s, d.altitude_m, d.speed_m_s, d.mach, d.dynamic_pressure_pa
                    );
                    if let Some(p) = peak {
                        let _ = write!(
                            o,
                            "; peak {:.3} kN at t = {:.3} s",
                            p.force_n / 1e3,
                            p.time_s
                        );
                    }
                    if let Some(c) = &st.envelope.max_force {
                        let _ = write!(
                            o,
                            " (limit {:.3} kN, margin {:+.1} %)",
                            c.limit / 1e3,
                            100.0 * c.margin
                        );
                    }
                    let _ = writeln!(
                        o,
                        "; envelope {}",
                        if st.envelope.pass { "PASS" } else { "FAIL" }
                    );
                    if let Some(snatch) = &st.snatch_force {
                        let _ = write!(
                            o,
                            "    elastic lines: snatch {:.3} kN at t = {:.4} s",
                            snatch.force_n / 1e3,
                            snatch.time_s
                        );
                        if let Some(p) = &st.inflation_peak_force {
                            let _ = write!(
                                o,
                                ", inflation peak {:.3} kN at t = {:.4} s",
                                p.force_n / 1e3,
                                p.time_s
                            );
                        }
                        let _ = writeln!(o);
                    }
                    for p in &st.peaks {
                        let _ = writeln!(
                            o,
                            "    {}: from t = {:.2} s, peak {:.3} kN at t = {:.3} s ({:.0} m)",
                            p.name,
                            p.start_time_s,
                            p.force_n / 1e3,
                            p.time_s,
                            p.altitude_m
                        );
                    }
                }
                (None, _) => {
                    let _ = writeln!(o, "  {}: NOT deployed before landing", st.name);
                }
            }
        }
        let l = &s.landing;
        let _ = writeln!(
            o,
            "  landing: t = {:.1} s, {:.2} m/s, range {:.0} m",
            l.time_s, l.speed_m_s, l.range_m
        );
        let _ = writeln!(
            o,
            "  landing point: {:.6}° {}, {:.6}° {}; {:.1} m north, {:.1} m east of the launch site (drift {:.1} m, bearing {:.1}°)",
            l.latitude_deg.abs(),
            if l.latitude_deg < 0.0 { "S" } else { "N" },
            l.longitude_deg.abs(),
            if l.longitude_deg < 0.0 { "W" } else { "E" },
            l.north_m,
            l.east_m,
            l.drift_m,
            l.bearing_deg
        );
        for v in &s.mass_variants {
            let _ = writeln!(
                o,
                "  mass x{:.2} ({:.2} kg): landing {:.2} m/s at t = {:.1} s; peak loads {}",
                v.mass_factor,
                v.mass_kg,
                v.summary.landing.speed_m_s,
                v.summary.landing.time_s,
                v.summary
                    .stages
                    .iter()
                    .map(|st| format!(
                        "{} {:.3} kN",
                        st.name,
                        st.peak_force.map_or(0.0, |p| p.force_n) / 1e3
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        o
    }
}
