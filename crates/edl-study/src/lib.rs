//! edl-study: run single cases and studies of many cases (grid searches, Monte Carlo,
//! sensitivity analysis) in parallel and bit-reproducibly.
//!
//! - [`single`]: one case file → trajectory.csv, events.csv, summary.json, SVG plots (with a
//!   ground track for a 3-D ParSim run).
//! - [`spec`]: the study file format; [`path`]: parameter paths into a case;
//!   [`metrics`]: metric names (the flattened summary); [`dist`]: distributions and sampling.
//! - [`study`]: a loaded study and its parallel execution (rayon; run i depends only on
//!   (seed, i)); [`load`]: reading files, running a study into a directory, shards.
//! - [`table`], [`stats`], [`output`], [`plots`]: results, statistics, sensitivity, report.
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
//! validate the typed case, run it, flatten its summary into metrics → rows in index order →
//! runs.csv, statistics.csv, violations.csv, sensitivity.csv, summary.md, SVG plots.
#![warn(missing_docs)]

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

pub use error::StudyError;
pub use load::{
    CaseKind, Overrides, RunOptions, StudyOutcome, check_study, detect_case_kind, load_study,
    load_study_with, parse_range, run_study,
};
pub use output::merge;
/// The JSON crate of [`sim::Simulator`]'s values, re-exported for implementers.
pub use serde_json;
pub use single::{CaseCheck, CaseRun, check_case, run_case};
pub use study::Study;
