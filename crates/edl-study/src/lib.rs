//! edl-study: run single cases and studies of many cases (grid searches, Monte Carlo,
//! sensitivity analysis) in parallel and bit-reproducibly.
//!
//! - [`single`]: one case file → trajectory.csv, events.csv, summary.json, SVG plots (with a
//!   ground track for a 3-D ParSim run).
//! - [`spec`]: the study file format; [`path`]: parameter paths into a case;
//!   [`metrics`]: metric names (the flattened summary); [`dist`]: distributions and sampling.
//! - [`study`]: a loaded study and its parallel execution (rayon; run i depends only on
//!   (seed, i)); [`load`]: reading files, running a study into a directory, shards.
//! - [`table`], [`stats`], [`output`], [`plots`]: results, statistics, sensitivity, report;
//!   [`columns`]: what a table keeps per run (inputs and metric values as `f64`, no names);
//!   [`error`] and [`merge_error`]: what can go wrong (typed, with the values at fault).
//! - Landing dispersion: [`landing`] (the analysis of a study's landing points),
//!   [`dispersion`] (mean, covariance, ellipses, CEP), [`zones`] (recovery and keep-out zones,
//!   point in polygon), [`study_geo`] (surface, launch site, zones, nominal track),
//!   [`map_features`] with its exports [`geojson`] (RFC 7946) and [`kml`] (KML 2.2),
//!   [`landing_map`] (the SVG map) and [`landing_outputs`] (the files).
//! - [`in_memory`]: a case from a file or a JSON value run into data (trajectory and event
//!   columns, summary) and a study run without writing files, for the Python bindings.
//! - [`sim`]: the small trait over the simulators (ParSim, TumSim, and a toy for tests).
//! - [`staging`]: outputs written into a temporary directory and moved into place, stale
//!   files of earlier runs removed; [`finite`]: JSON that refuses non-finite numbers.
//!
//! The data flow of a study (DESIGN.md §3): study.ron → base case (serialised to a JSON value)
//! and sampler → for run i: override the parameters of the base value by path, deserialise and
//! validate the typed case, run it, flatten its summary into metrics, reduced on the worker to
//! the nominal run's columns → rows in index order →
//! runs.csv, statistics.csv, violations.csv, sensitivity.csv, summary.md, SVG plots.
//!
//! # Example
//! A grid search over the mass of a payload under an open canopy (an inline ParSim base case:
//! flat Earth, uniform air), run in memory: each landing speed is the terminal speed
//! √(2 m g / (ρ Σ C_D·S)). [`load_study`] reads a study file and [`run_study`] writes what
//! `edl study` writes.
//! ```
//! use edl_study::in_memory::run_study_in_memory;
//! use edl_study::load::load_study_text;
//! use edl_study::{Overrides, RunOptions};
//!
//! let text = r#"Study(
//!     base: ParSim((
//!         earth: (model: Flat, flat_g_m_s2: 9.80665),
//!         atmosphere: Constant(density_kg_m3: 1.225, speed_of_sound_m_s: 340.294),
//!         initial: (altitude_m: 1000.0, speed_m_s: 0.0, flight_path_angle_deg: -90.0),
//!         body: (mass_kg: 4.0, diameter_m: 0.15, nose_radius_m: 0.05, drag: Constant(cd: 0.5)),
//!         stages: [(name: "main", area_m2: Some(1.5), cd0: 0.8,
//!                   trigger: TimeAfterRelease(time_s: 0.0), inflation: Instant)],
//!     )),
//!     method: Grid(axes: [(parameter: "body.mass_kg", values: List([2.0, 4.0, 8.0]))]),
//! )"#;
//! let here = std::path::Path::new(".");
//! let study = load_study_text(text.into(), "mass.ron".into(), here, &Overrides::default())?;
//! let results = run_study_in_memory(&study, &RunOptions::default(), None, None)?;
//! let table = &results.table;
//! let speed = table.metric_index("landing.speed_m_s").unwrap();
//! let drag_area_m2 = 0.8 * 1.5 + 0.5 * std::f64::consts::PI * 0.075 * 0.075;
//! for row in table.rows() {
//!     let mass_kg = row.inputs[0];
//!     let terminal_m_s = (2.0 * mass_kg * 9.80665 / (1.225 * drag_area_m2)).sqrt();
//!     let landing_m_s = row.value(speed).unwrap();
//!     assert!((landing_m_s - terminal_m_s).abs() < 1e-5 * terminal_m_s); // default rtol 5e-5
//! }
//! assert_eq!(table.len(), 3);
//! # Ok::<(), edl_study::StudyError>(())
//! ```
#![warn(missing_docs)]

pub mod cells;
pub mod columns;
pub mod dispersion;
pub mod dist;
pub mod error;
pub mod finite;
pub mod geojson;
pub mod hash;
pub mod in_memory;
pub mod kml;
pub mod labels;
pub mod landing;
pub mod landing_map;
pub mod landing_outputs;
pub mod load;
pub mod map_features;
pub mod merge_error;
pub mod metric_walk;
pub mod metrics;
pub mod output;
pub mod override_value;
pub mod path;
pub mod plot;
pub mod plots;
pub mod provenance;
pub mod report_html;
pub mod run_plots;
pub mod sim;
pub mod single;
pub mod spec;
pub mod staging;
pub mod stats;
pub mod study;
pub mod study_geo;
pub mod table;
pub mod zones;

pub use error::{CaseFailure, RunError, StudyError};
pub use load::{
    CaseKind, Overrides, RunOptions, StudyOutcome, check_study, detect_case_kind, load_study,
    load_study_with, parse_range, run_study,
};
pub use merge_error::{MergeError, RangeProblem, RowProblem};
pub use output::merge;
/// The JSON crate of [`sim::Simulator`]'s values, re-exported for implementers.
pub use serde_json;
pub use single::{CaseCheck, CaseRun, check_case, run_case};
pub use study::Study;
