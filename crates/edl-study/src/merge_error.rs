//! Why shard directories cannot be merged: [`MergeError`], carried by
//! [`StudyError::Merge`](crate::StudyError::Merge), and [`RowProblem`], what is wrong with one
//! row of a shard's runs.csv or nominal.csv.
//!
//! Each variant carries the offending values (the shard directory or file, the run indices,
//! the expected and found hashes, seeds, counts and cells) so that a caller can branch on the
//! reason; each prints the message `edl study merge` has always printed after `cannot merge: `
//! (the CLI's hostile-input tests match on it). The checks themselves are listed in the
//! [`crate::output`] docs.

use std::path::PathBuf;

/// A reason a set of shard directories cannot be merged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// No shard directory was named.
    #[error("no shard directories given")]
    NoShards,
    /// `--out` is an input shard or lies inside one: merging would overwrite it.
    #[error(
        "--out {} is or lies inside the input shard {}: merging would overwrite it",
        out.display(),
        shard.display()
    )]
    OutInsideShard {
        /// The output directory, as given.
        out: PathBuf,
        /// The shard directory it is or lies inside, as given.
        shard: PathBuf,
    },
    /// A shard.json that does not parse as a shard description.
    #[error("{}: not a shard description: {source}", path.display())]
    NotAShard {
        /// The shard.json file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A shard.json of another format version than this edl writes.
    #[error(
        "{}: unknown format `{found}` (expected `{expected}`: rerun the shard with this edl)",
        path.display()
    )]
    UnknownFormat {
        /// The shard.json file.
        path: PathBuf,
        /// The format it records.
        found: String,
        /// The format this edl writes.
        expected: &'static str,
    },
    /// A shard of another study (study hash, seed or run count) than the first shard.
    #[error(
        "{} comes from another study (hash {hash}, seed {seed}, {total_runs} runs) than {} (hash {first_hash}, seed {first_seed}, {first_total_runs} runs)",
        dir.display(),
        first.display()
    )]
    OtherStudy {
        /// The shard directory.
        dir: PathBuf,
        /// Its study hash.
        hash: String,
        /// Its seed.
        seed: u64,
        /// Its total number of runs.
        total_runs: usize,
        /// The first shard (in range order).
        first: PathBuf,
        /// The first shard's study hash.
        first_hash: String,
        /// The first shard's seed.
        first_seed: u64,
        /// The first shard's total number of runs.
        first_total_runs: usize,
    },
    /// A shard run with another simulator or other budget overrides than the first shard.
    #[error(
        "{} was run with other settings ({simulator}, overrides [{}]) than {} ({first_simulator}, overrides [{}])",
        dir.display(),
        overrides.join(", "),
        first.display(),
        first_overrides.join(", ")
    )]
    OtherSettings {
        /// The shard directory.
        dir: PathBuf,
        /// Its simulator.
        simulator: String,
        /// Its overrides.
        overrides: Vec<String>,
        /// The first shard (in range order).
        first: PathBuf,
        /// The first shard's simulator.
        first_simulator: String,
        /// The first shard's overrides.
        first_overrides: Vec<String>,
    },
    /// A shard whose run range is empty, overlaps the previous shard's or leaves a gap.
    #[error(
        "{} (runs {start}..{end}) {problem}: runs {expected_start}..{expected_end} expected next",
        dir.display()
    )]
    Range {
        /// The shard directory.
        dir: PathBuf,
        /// First run of the shard.
        start: usize,
        /// One past its last run.
        end: usize,
        /// What is wrong with the range.
        problem: RangeProblem,
        /// The first run expected next (one past the previous shard's last).
        expected_start: usize,
        /// The end of the range the message expects.
        expected_end: usize,
    },
    /// Runs at the end of the study that no shard holds.
    #[error("runs {start}..{end} are in no shard")]
    MissingRuns {
        /// First run missing.
        start: usize,
        /// The study's total number of runs.
        end: usize,
    },
    /// shard.json records no checksum of a file the merge reads.
    #[error("{}: shard.json records no checksum of {file}", dir.display())]
    NoChecksum {
        /// The shard directory.
        dir: PathBuf,
        /// The file's name.
        file: String,
    },
    /// A shard file whose checksum is not the one recorded in shard.json.
    #[error(
        "{}: {file} has checksum {actual}, but shard.json recorded {recorded} when the shard was written: the file was changed or replaced",
        path.display()
    )]
    Checksum {
        /// The file's path.
        path: PathBuf,
        /// The file's name.
        file: String,
        /// Its checksum now (FNV-1a 64, 16 hex digits).
        actual: String,
        /// The checksum shard.json recorded.
        recorded: String,
    },
    /// A shard's study.ron that does not hash to the study hash.
    #[error("{}: study.ron does not match the study hash {hash}", dir.display())]
    StudyFile {
        /// The shard directory.
        dir: PathBuf,
        /// The study hash of the shards.
        hash: String,
    },
    /// A shard's study.ron that is not UTF-8 text.
    #[error("{}: study.ron is not UTF-8", dir.display())]
    StudyNotText {
        /// The shard directory.
        dir: PathBuf,
    },
    /// A CSV file whose header line names another study (input hash or seed).
    #[error(
        "{}: its header says input_hash={} seed={}, but the study has input_hash={input_hash} seed={seed}: the file comes from another study",
        path.display(),
        found_hash.as_deref().unwrap_or("(none)"),
        found_seed.as_deref().unwrap_or("(none)")
    )]
    CsvProvenance {
        /// The CSV file.
        path: PathBuf,
        /// The input hash of its header (None: absent).
        found_hash: Option<String>,
        /// The seed of its header, as written (None: absent).
        found_seed: Option<String>,
        /// The study's input hash.
        input_hash: String,
        /// The study's seed.
        seed: u64,
    },
    /// A nominal.csv that does not hold exactly one row.
    #[error("{}: nominal.csv holds {rows} rows, expected 1", dir.display())]
    NominalRows {
        /// The shard directory.
        dir: PathBuf,
        /// The number of rows it holds.
        rows: usize,
    },
    /// A row of runs.csv that holds another run than its place in the shard's range.
    #[error(
        "{}: runs.csv row {row} holds run {found}, expected run {expected} (the shard holds runs {start}..{end} in order)",
        dir.display()
    )]
    RunOrder {
        /// The shard directory.
        dir: PathBuf,
        /// The data row, from 1.
        row: usize,
        /// The run index it holds.
        found: usize,
        /// The run index expected there.
        expected: usize,
        /// First run of the shard.
        start: usize,
        /// One past its last run.
        end: usize,
    },
    /// A runs.csv with fewer or more rows than the shard's range.
    #[error(
        "{}: runs.csv holds {found} runs, expected {expected} (runs {start}..{end})",
        dir.display()
    )]
    RunCount {
        /// The shard directory.
        dir: PathBuf,
        /// The number of rows it holds.
        found: usize,
        /// The number of runs in the shard's range.
        expected: usize,
        /// First run of the shard.
        start: usize,
        /// One past its last run.
        end: usize,
    },
    /// No shard holds a nominal run.
    #[error("no nominal run")]
    NoNominal,
    /// A file that must be the same in every shard (the nominal run, geo.json) differs.
    #[error("{}: {what} differs from that of {}", dir.display(), first.display())]
    Differs {
        /// The shard directory.
        dir: PathBuf,
        /// What differs (`the nominal run`, `geo.json`).
        what: &'static str,
        /// The first shard (in range order).
        first: PathBuf,
    },
    /// A geo.json that is not a study geography.
    #[error("{}: geo.json is not a study geography: {source}", dir.display())]
    Geography {
        /// The shard directory.
        dir: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A runs.csv or nominal.csv the CSV reader rejects (unreadable, ragged).
    #[error("{}: {source}", path.display())]
    Csv {
        /// The CSV file.
        path: PathBuf,
        /// The reader's error.
        #[source]
        source: csv::Error,
    },
    /// A runs.csv or nominal.csv whose header is not that of the study.
    #[error(
        "{}: unexpected header (expected index, {}, metrics…, warnings, status, error)",
        path.display(),
        parameters.join(", ")
    )]
    Header {
        /// The CSV file.
        path: PathBuf,
        /// The study's parameter columns, expected after `index`.
        parameters: Vec<String>,
    },
    /// A data row of a runs.csv or nominal.csv with a bad cell.
    #[error("{}: data row {row}: {problem}", path.display())]
    Row {
        /// The CSV file.
        path: PathBuf,
        /// The data row, from 1.
        row: usize,
        /// What is wrong with it.
        problem: RowProblem,
    },
}

/// What is wrong with a shard's run range ([`MergeError::Range`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum RangeProblem {
    /// The range holds no run.
    Empty,
    /// It starts before the previous shard's end.
    Overlaps,
    /// It starts after the previous shard's end.
    Gap,
}

impl std::fmt::Display for RangeProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RangeProblem::Empty => "is empty",
            RangeProblem::Overlaps => "overlaps the previous shard",
            RangeProblem::Gap => "leaves a gap before it",
        })
    }
}

/// What is wrong with one data row of a runs.csv or nominal.csv ([`MergeError::Row`]).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RowProblem {
    /// The row has another number of cells than the header.
    #[error("{found} cells, expected {expected}")]
    Cells {
        /// Cells in the row.
        found: usize,
        /// Cells in the header.
        expected: usize,
    },
    /// A numeric cell that does not parse as a number.
    #[error("`{column}` holds `{text}`, not a number")]
    NotANumber {
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    /// A numeric cell holding NaN or an infinity.
    #[error("`{column}` holds `{text}`, not a finite number")]
    NotFinite {
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    /// An index cell that is not a run number (nor `nominal`).
    #[error("the index `{text}` is not a run number")]
    Index {
        /// The cell.
        text: String,
    },
    /// A string parameter's cell that is not one of its Choice's values.
    #[error("`{column}` holds `{text}`, which is not one of its Choice's values")]
    NotAChoice {
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    /// A `warnings` cell that is not a count.
    #[error("`warnings` holds `{text}`, not a count")]
    Warnings {
        /// The cell.
        text: String,
    },
    /// A failed or invalid run with metric values (an `ok` row edited).
    #[error("a run with status `{status}` holds metric values (an `ok` row edited?)")]
    MetricsOfFailedRun {
        /// Its status.
        status: String,
    },
    /// An `ok` run with an error message.
    #[error("an `ok` run holds an error message")]
    ErrorOfOkRun,
    /// A status other than `ok`, `invalid` and `failed`.
    #[error("unknown status `{status}`")]
    Status {
        /// The cell.
        status: String,
    },
}
