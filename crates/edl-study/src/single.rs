//! `edl run` and `edl check`: one case file.
//!
//! `run_case` writes into the output directory:
//! - `trajectory.csv` and `events.csv` (the simulator's own writers),
//! - `summary.json`: the simulator's summary plus a `provenance` object (edl version, git
//!   revision, FNV-1a hash of the case file),
//! - SVG plots ([`crate::run_plots`]): ParSim: `altitude.svg`, `speed.svg`, `forces.svg`,
//!   `opening_<stage>.svg` per deployed stage, `line_stretch_<stage>.svg` per stage that reached
//!   line stretch and `ground_track.svg` for a 3-D run; TumSim:
//!   `altitude.svg`, `speed.svg`, `attitude.svg`, `euler_angles.svg`, `body_rates.svg`;
//! - `report.html` ([`crate::report_html`]; [`run_case_with`] can leave it out),
//! - `trajectory.geojson` (RFC 7946) and `trajectory.kml` (KML 2.2, the track with
//!   `altitudeMode` absolute): the trajectory (thinned to at most
//!   [`crate::study_geo::MAX_TRACK_POINTS`] rows, the last kept) as a LineString with the
//!   altitude, the landing point (its last row) and, for ParSim, the launch site
//!   ([`crate::study_geo::parsim_surface_and_site`]); see [`crate::map_features::run_features`].
//!
//! The case is read and validated (with the command-line [`Overrides`] of its budget applied)
//! before anything is created; the outputs are staged beside `dir` and moved into place when
//! complete ([`crate::staging`]), so a failed run leaves the previous results as they were.
//! summary.json never holds a non-finite number ([`crate::finite`]): the run fails instead.

use std::path::Path;

use edl_core::case_error::CaseError;
use edl_core::warning::Warning;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{CaseFailure, NON_FINITE_RESULT, RunError, StudyError};
use crate::load::{CaseKind, Overrides, detect_case_kind};
use crate::output::write_atomic;
use crate::plot::Marker;
use crate::provenance::Provenance;
use crate::run_plots::{NamedPlot, event_label, parsim_plots, tumsim_plots};
use crate::staging::Staging;

/// What `edl check` found in a case file.
#[derive(Debug, Clone)]
pub struct CaseCheck {
    /// The simulator of the case.
    pub kind: CaseKind,
    /// Static warnings: legal but suspicious features seen without running.
    pub warnings: Vec<Warning>,
}

/// What `edl run` produced, besides the files.
#[derive(Debug, Clone)]
pub struct CaseRun {
    /// The simulator's short report.
    pub report: String,
    /// The warnings of the run (also in summary.json under `warnings`).
    pub warnings: Vec<Warning>,
}

fn read_text(path: &Path) -> Result<(String, String), StudyError> {
    let text = std::fs::read_to_string(path).map_err(|e| StudyError::read(path, e))?;
    Ok((text, path.display().to_string()))
}

/// The typed case with the overrides written in by parameter path, then validated.
fn prepared<C: Serialize + DeserializeOwned>(
    case: C,
    file: &str,
    overrides: &Overrides,
    validate: impl Fn(&C) -> Result<(), CaseError>,
) -> Result<C, StudyError> {
    let case = if *overrides == Overrides::default() {
        case
    } else {
        let mut value = serde_json::to_value(&case).map_err(|e| json_failure(file, e))?;
        overrides.apply(&mut value)?;
        C::deserialize(&value).map_err(|e| json_failure(file, e))?
    };
    validate(&case).map_err(CaseFailure::from)?;
    Ok(case)
}

/// The error of a case that does not convert to or from its JSON value.
pub(crate) fn json_failure(file: &str, source: serde_json::Error) -> StudyError {
    StudyError::Case(CaseFailure::Json {
        file: file.to_string(),
        source,
    })
}

/// The ParSim case of a file, overridden and validated (a sounding read relative to `dir`).
fn parsim_case(
    text: &str,
    file: &str,
    dir: Option<&Path>,
    overrides: &Overrides,
) -> Result<edl_parsim::ParSimCase, StudyError> {
    let case =
        edl_parsim::ParSimCase::from_ron_str_in(text, file, dir).map_err(CaseFailure::from)?;
    prepared(case, file, overrides, |c| c.validate_in(dir))
}

/// The TumSim case of a file, overridden and validated (a sounding read relative to `dir`).
fn tumsim_case(
    text: &str,
    file: &str,
    dir: Option<&Path>,
    overrides: &Overrides,
) -> Result<edl_tumsim::TumSimCase, StudyError> {
    let case =
        edl_tumsim::TumSimCase::from_ron_str_in(text, file, dir).map_err(CaseFailure::from)?;
    prepared(case, file, overrides, |c| c.validate_in(dir))
}

/// The flight case of a file, overridden and validated (a sounding read relative to `dir`).
fn flight_case(
    text: &str,
    file: &str,
    dir: Option<&Path>,
    overrides: &Overrides,
) -> Result<edl_flight::FlightCase, StudyError> {
    let case =
        edl_flight::FlightCase::from_ron_str_in(text, file, dir).map_err(CaseFailure::from)?;
    prepared(case, file, overrides, |c| c.validate_in(dir))
}

/// Validates a case file without running it (with the overrides applied, as `edl run`
/// would); returns its kind and its static warnings.
pub fn check_case(path: &Path, overrides: &Overrides) -> Result<CaseCheck, StudyError> {
    let (text, file) = read_text(path)?;
    let kind = detect_case_kind(&text, &file)?;
    let warnings = match kind {
        CaseKind::ParSim => {
            let case = parsim_case(&text, &file, path.parent(), overrides)?;
            edl_parsim::case_warnings(&case)
        }
        CaseKind::TumSim => {
            // TumSim's warnings (a stop or report altitude never reached) need the run.
            tumsim_case(&text, &file, path.parent(), overrides)?;
            Vec::new()
        }
        CaseKind::Flight => {
            let case = flight_case(&text, &file, path.parent(), overrides)?;
            edl_flight::phases::case_warnings(&case)
        }
    };
    Ok(CaseCheck { kind, warnings })
}

/// Runs a case file and writes its outputs into `dir`, report.html included; returns the
/// simulator's short report and the run's warnings.
pub fn run_case(path: &Path, dir: &Path, overrides: &Overrides) -> Result<CaseRun, StudyError> {
    run_case_with(path, dir, overrides, true)
}

/// [`run_case`], writing `report.html` ([`crate::report_html`]) only when `html_report`.
pub fn run_case_with(
    path: &Path,
    dir: &Path,
    overrides: &Overrides,
    html_report: bool,
) -> Result<CaseRun, StudyError> {
    let (text, file) = read_text(path)?;
    let provenance = Provenance::new(text.as_bytes(), 0, path.parent());
    match detect_case_kind(&text, &file)? {
        CaseKind::ParSim => {
            let case = parsim_case(&text, &file, path.parent(), overrides)?;
            run_parsim(&case, path.parent(), dir, &provenance, html_report)
        }
        CaseKind::TumSim => {
            let case = tumsim_case(&text, &file, path.parent(), overrides)?;
            run_tumsim(&case, path.parent(), dir, &provenance, html_report)
        }
        CaseKind::Flight => {
            let case = flight_case(&text, &file, path.parent(), overrides)?;
            run_flight(&case, path.parent(), dir, &provenance, html_report)
        }
    }
}

/// trajectory.geojson and trajectory.kml of a run (module docs); none without finite
/// latitude, longitude and altitude series.
fn track_exports(
    series: &dyn Fn(&str) -> Option<Vec<f64>>,
    site: Option<[f64; 2]>,
    title: &str,
    provenance: &Provenance,
    out: &Path,
) -> Result<Vec<(String, String)>, StudyError> {
    let Some(track) = crate::study_geo::Track::from_series(series) else {
        return Ok(Vec::new());
    };
    let speed = series("speed_m_s").and_then(|v| v.last().copied());
    let features = crate::map_features::run_features(site, &track, speed);
    let line = provenance.line();
    let bad = |name: &str, e: String| StudyError::non_finite(Some(out.join(name)), None, e);
    let refs: Vec<&crate::map_features::MapFeature> = features.iter().collect();
    let kml = crate::kml::to_kml(&refs, title, &line).map_err(|e| bad("trajectory.kml", e))?;
    let geojson =
        crate::geojson::to_geojson(features, &line).map_err(|e| bad("trajectory.geojson", e))?;
    Ok(vec![
        ("trajectory.geojson".to_string(), geojson),
        ("trajectory.kml".to_string(), kml),
    ])
}

/// What a run writes besides its CSVs.
struct RunFiles<'a> {
    /// The case's name and the simulator's, for titles.
    name: &'a str,
    simulator: &'a str,
    /// The plots ([`crate::run_plots`]).
    plots: Vec<NamedPlot>,
    /// trajectory.geojson and trajectory.kml.
    maps: Vec<(String, String)>,
    /// The events (label, time \[s\]) for report.html; None: no report.
    report: Option<Vec<Marker>>,
}

fn write_outputs<W1, W2>(
    out: &Path,
    provenance: &Provenance,
    summary: serde_json::Value,
    trajectory: W1,
    events: W2,
    files: RunFiles<'_>,
) -> Result<(), StudyError>
where
    W1: FnOnce(&mut Vec<u8>) -> std::io::Result<()>,
    W2: FnOnce(&mut Vec<u8>) -> std::io::Result<()>,
{
    let staging = Staging::begin(out)?;
    let dir = staging.dir();
    let mut buf = Vec::new();
    trajectory(&mut buf).map_err(|e| StudyError::io(out.join("trajectory.csv"), e))?;
    write_atomic(&dir.join("trajectory.csv"), &buf)?;
    let mut buf = Vec::new();
    events(&mut buf).map_err(|e| StudyError::io(out.join("events.csv"), e))?;
    write_atomic(&dir.join("events.csv"), &buf)?;
    let mut summary = summary;
    if let serde_json::Value::Object(map) = &mut summary {
        map.insert(
            "provenance".into(),
            crate::finite::to_value(provenance)
                .map_err(|e| StudyError::non_finite(None, None, e))?,
        );
    }
    let json = crate::finite::to_string_pretty(&summary)
        .map_err(|e| StudyError::non_finite(Some(out.join("summary.json")), None, e))?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    for (name, svg) in files.plots {
        let svg = svg.map_err(|e| StudyError::io(out.join(&name), std::io::Error::other(e)))?;
        write_atomic(
            &dir.join(&name),
            crate::plot::stamp(svg, &provenance.line()).as_bytes(),
        )?;
    }
    for (name, text) in files.maps {
        write_atomic(&dir.join(&name), text.as_bytes())?;
    }
    if let Some(events) = files.report {
        let html = crate::report_html::run_report(
            dir,
            files.name,
            files.simulator,
            &summary,
            &events,
            provenance,
        );
        crate::report_html::write(dir, &html)?;
    }
    staging.commit()
}

/// summary.json's content: the typed summary, refused if it holds a non-finite number.
fn summary_value<S: Serialize>(summary: &S, out: &Path) -> Result<serde_json::Value, StudyError> {
    crate::finite::to_value(summary).map_err(|e| {
        StudyError::non_finite(Some(out.join("summary.json")), Some(NON_FINITE_RESULT), e)
    })
}

/// What a simulator's output gives the files of a single run (implemented for ParSim's,
/// TumSim's and a flight's output), so that one function writes them.
trait SimulatorOutput {
    fn trajectory_csv(&self, w: &mut Vec<u8>) -> std::io::Result<()>;
    fn events_csv(&self, w: &mut Vec<u8>) -> std::io::Result<()>;
    fn printed_report(&self) -> String;
}

macro_rules! simulator_output {
    ($($t:ty),*) => {$(
        impl SimulatorOutput for $t {
            fn trajectory_csv(&self, w: &mut Vec<u8>) -> std::io::Result<()> {
                self.write_trajectory_csv(w)
            }
            fn events_csv(&self, w: &mut Vec<u8>) -> std::io::Result<()> {
                self.write_events_csv(w)
            }
            fn printed_report(&self) -> String {
                self.print_report()
            }
        }
    )*};
}
simulator_output!(
    edl_parsim::RunOutput,
    edl_tumsim::RunOutput,
    edl_flight::FlightOutput
);

/// Writes a run's files (summary.json, trajectory.csv, events.csv, plots, maps, report.html)
/// and returns what `edl run` prints.
fn finish_run(
    out: &impl SimulatorOutput,
    dir: &Path,
    provenance: &Provenance,
    summary: serde_json::Value,
    files: RunFiles<'_>,
    warnings: Vec<Warning>,
) -> Result<CaseRun, StudyError> {
    write_outputs(
        dir,
        provenance,
        summary,
        |w| out.trajectory_csv(w),
        |w| out.events_csv(w),
        files,
    )?;
    Ok(CaseRun {
        report: out.printed_report(),
        warnings,
    })
}

/// The plots and track maps of a run with ParSim's trajectory columns (a ParSim run, or a
/// flight over both of its phases): a force plot of every `*_N` column, the events marked,
/// the ground track measured from `descent`'s launch site; and the files to write.
#[allow(clippy::too_many_arguments)]
fn descent_files<'a>(
    name: &'a str,
    simulator: &'a str,
    series: &dyn Fn(&str) -> Option<Vec<f64>>,
    columns: Vec<String>,
    events: Vec<Marker>,
    summary: &serde_json::Value,
    descent: &edl_parsim::ParSimCase,
    provenance: &Provenance,
    dir: &Path,
    html_report: bool,
) -> Result<RunFiles<'a>, StudyError> {
    let force_columns: Vec<&str> = columns
        .iter()
        .map(String::as_str)
        .filter(|c| c.ends_with("_N"))
        .collect();
    let plots = parsim_plots(name, &series, &force_columns, &events, summary);
    let site = crate::study_geo::parsim_surface_and_site(descent)?.1;
    let maps = track_exports(series, Some(site), name, provenance, dir)?;
    Ok(RunFiles {
        name,
        simulator,
        plots,
        maps,
        report: html_report.then_some(events),
    })
}

fn run_parsim(
    case: &edl_parsim::ParSimCase,
    case_dir: Option<&Path>,
    dir: &Path,
    provenance: &Provenance,
    html_report: bool,
) -> Result<CaseRun, StudyError> {
    let out = edl_parsim::run_in(case, case_dir).map_err(RunError::from)?;
    let summary = summary_value(out.summary(), dir)?;
    let events: Vec<Marker> = out
        .events()
        .iter()
        .map(|e| (event_label(&e.kind, &e.stage), e.time_s))
        .collect();
    let files = descent_files(
        &case.name,
        "ParSim",
        &|c: &str| out.series(c),
        out.trajectory_columns(),
        events,
        &summary,
        case,
        provenance,
        dir,
        html_report,
    )?;
    let warnings = out.summary().warnings.clone();
    finish_run(&out, dir, provenance, summary, files, warnings)
}

fn run_tumsim(
    case: &edl_tumsim::TumSimCase,
    case_dir: Option<&Path>,
    dir: &Path,
    provenance: &Provenance,
    html_report: bool,
) -> Result<CaseRun, StudyError> {
    let out = edl_tumsim::run_in(case, case_dir).map_err(RunError::from)?;
    let summary = summary_value(out.summary(), dir)?;
    let series = |c: &str| out.series(c);
    let events: Vec<Marker> = out
        .events()
        .iter()
        .map(|e| (event_label(&e.kind.label(), ""), e.sample.time_s()))
        .collect();
    let plots = tumsim_plots(&case.name, &series, &events);
    let maps = track_exports(&series, None, "edl TumSim run", provenance, dir)?;
    let files = RunFiles {
        name: &case.name,
        simulator: "TumSim",
        plots,
        maps,
        report: html_report.then_some(events),
    };
    let warnings = out.summary().warnings.clone();
    finish_run(&out, dir, provenance, summary, files, warnings)
}

/// A flight (edl-flight): the whole flight's trajectory (a column only where every row has a
/// value: the plots and maps of ParSim's run over both phases, the hand-off marked as an
/// event), its events and its summary.
fn run_flight(
    case: &edl_flight::FlightCase,
    case_dir: Option<&Path>,
    dir: &Path,
    provenance: &Provenance,
    html_report: bool,
) -> Result<CaseRun, StudyError> {
    let out = edl_flight::run_in(case, case_dir).map_err(RunError::from)?;
    let summary = summary_value(out.summary(), dir)?;
    let events: Vec<Marker> = out
        .events()
        .iter()
        .map(|e| (event_label(&e.kind, &e.stage), e.time_s))
        .collect();
    let files = descent_files(
        &case.name,
        "edl-flight (TumSim, then ParSim)",
        &|c: &str| out.series(c).and_then(|v| v.into_iter().collect()),
        out.trajectory_columns(),
        events,
        &summary,
        out.descent_case(),
        provenance,
        dir,
        html_report,
    )?;
    let warnings = out.summary().descent.warnings.clone();
    finish_run(&out, dir, provenance, summary, files, warnings)
}
