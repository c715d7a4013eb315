//! The errors of reading reference data.

use std::path::PathBuf;

/// Why a reference file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ValidationError {
    /// The file could not be opened or its header read.
    #[error("{path}: {source}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// What the CSV reader said.
        source: csv::Error,
    },
    /// A row could not be read (a wrong number of fields, say).
    #[error("{path}: row {row}: {source}")]
    Row {
        /// The file.
        path: PathBuf,
        /// The data row, from 1.
        row: usize,
        /// What the CSV reader said.
        source: csv::Error,
    },
    /// A cell is not a number.
    #[error("{path}: row {row}, column {column}: `{cell}` is not a number")]
    NotANumber {
        /// The file.
        path: PathBuf,
        /// The data row, from 1.
        row: usize,
        /// The column, from 1.
        column: usize,
        /// The cell's text.
        cell: String,
    },
    /// The file has a header but no data rows.
    #[error("{path} has no data rows")]
    NoRows {
        /// The file.
        path: PathBuf,
    },
    /// A column the comparison needs is missing.
    #[error("{path}: no column `{column}`")]
    MissingColumn {
        /// The file (or the name of the table).
        path: PathBuf,
        /// The column's header.
        column: String,
    },
}
