//! edl-validation: the one home of edl's comparisons with published reference data.
//!
//! The crates' tests (as a dev-dependency) and `cargo xtask validate` both call this crate, so
//! that each reference reader, each error measure and each gate exists once:
//! - [`data_set`]: where a data set is found (`EDL_US76_DIR`, `EDL_NESC_DIR`) and the rule
//!   that a missing data set is a skip locally and a failure under `CI`;
//! - [`numeric_csv`]: the reader of numeric CSV files with one header row (both data sets);
//! - [`us76`]: the US Standard Atmosphere 1976 reference table and published levels
//!   (NOAA-S/T 76-1562), their altitude bands and the worst-error measure;
//! - [`nesc`]: NASA's 6DOF check-cases (NASA/TM-2015-218675): the compared quantities, their
//!   differences, the 0.1 s comparison grid and the cases flown with their gates;
//! - [`gates`]: every tolerance, as a named constant with its source.
//!
//! The crate depends on edl-core (geodesy and rotations for the derived quantities) and
//! edl-atmos (the [`Atmosphere`](edl_atmos::Atmosphere) trait the US76 comparison evaluates);
//! the simulators are run by the callers, so that the tests of edl-parsim and edl-tumsim use
//! it without a cycle. edl-atmos's integration tests use it as a dev-dependency (a cycle
//! Cargo allows for integration tests, which link the one edl-atmos library). It is not published
//! (`publish = false`): the data sets it reads are never shipped with edl.
//!
//! ```
//! use edl_validation::nesc::{CASES, Simulator};
//!
//! // NASA check-case 1 (dragless sphere) flown by TumSim: altitude and east position gated
//! // at 1 mm against both SIM 4 and SIM 5.
//! let case = CASES.iter().find(|c| c.number == 1).expect("case 1 is flown");
//! assert_eq!(case.simulator, Simulator::TumSim);
//! assert_eq!(case.file(), "validation/cases/nesc_01.ron");
//! assert!(case.gates.iter().all(|g| g.tolerance == Some(1e-3) && g.sim4 && g.sim5));
//! ```
#![warn(missing_docs)]

pub mod data_set;
pub mod error;
pub mod gates;
pub mod nesc;
pub mod numeric_csv;
pub mod us76;

pub use error::ValidationError;
pub use numeric_csv::{NumericCsv, read_numeric_csv};
