//! Numeric CSV files with one header row: the format of both reference data sets.
//!
//! Lines starting with `#` are comments, cells are trimmed, every row has the header's number
//! of fields, an empty cell is NaN ("not given": the published levels leave some quantities
//! out). A column is found by its header's first occurrence (NASA's SIM 5 files repeat
//! `feVelocity_ft_s_Z` at the end).

use std::path::{Path, PathBuf};

use crate::ValidationError;

/// A numeric CSV file: header names and columns of f64 (empty cells are NaN).
#[derive(Debug)]
pub struct NumericCsv {
    path: PathBuf,
    headers: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl NumericCsv {
    /// The column with this header (its first occurrence).
    pub fn column(&self, name: &str) -> Result<&[f64], ValidationError> {
        let i = self.headers.iter().position(|h| h == name).ok_or_else(|| {
            ValidationError::MissingColumn {
                path: self.path.clone(),
                column: name.to_string(),
            }
        })?;
        Ok(&self.columns[i])
    }

    /// Number of data rows (at least one).
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Never true: a file without data rows is an error of [`read_numeric_csv`].
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Reads a CSV file of numbers with one header row.
pub fn read_numeric_csv(path: &Path) -> Result<NumericCsv, ValidationError> {
    let csv_error = |source| ValidationError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(false)
        .from_path(path)
        .map_err(csv_error)?;
    let headers: Vec<String> = reader
        .headers()
        .map_err(csv_error)?
        .iter()
        .map(str::to_string)
        .collect();
    let mut columns = vec![Vec::new(); headers.len()];
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(|source| ValidationError::Row {
            path: path.to_path_buf(),
            row: line + 1,
            source,
        })?;
        for (i, cell) in record.iter().enumerate() {
            let v = if cell.is_empty() {
                f64::NAN
            } else {
                cell.parse::<f64>()
                    .map_err(|_| ValidationError::NotANumber {
                        path: path.to_path_buf(),
                        row: line + 1,
                        column: i + 1,
                        cell: cell.to_string(),
                    })?
            };
            columns[i].push(v);
        }
    }
    if columns.first().is_none_or(Vec::is_empty) {
        return Err(ValidationError::NoRows {
            path: path.to_path_buf(),
        });
    }
    Ok(NumericCsv {
        path: path.to_path_buf(),
        headers,
        columns,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> PathBuf {
        let path =
            std::env::temp_dir().join(format!("edl-validation-{}-{name}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("{e}"));
        path
    }

    #[test]
    fn reads_numbers_comments_and_empty_cells() {
        let path = write("ok", "# comment\n a , b, a\n1.5, ,3\n-2e3,4,5\n");
        let csv = read_numeric_csv(&path).unwrap_or_else(|e| panic!("{e}"));
        std::fs::remove_file(&path).ok();
        assert_eq!(csv.len(), 2);
        assert_eq!(csv.column("a").ok(), Some(&[1.5, -2000.0][..]));
        let b = csv.column("b").unwrap_or_default();
        assert!(b[0].is_nan() && b[1] == 4.0);
        assert!(matches!(
            csv.column("c"),
            Err(ValidationError::MissingColumn { column, .. }) if column == "c"
        ));
    }

    #[test]
    fn rejects_text_ragged_rows_and_empty_files() {
        let bad = write("text", "a,b\n1,x\n");
        assert!(matches!(
            read_numeric_csv(&bad),
            Err(ValidationError::NotANumber {
                row: 1,
                column: 2,
                ..
            })
        ));
        let ragged = write("ragged", "a,b\n1,2\n3\n");
        assert!(matches!(
            read_numeric_csv(&ragged),
            Err(ValidationError::Row { row: 2, .. })
        ));
        let empty = write("empty", "a,b\n");
        assert!(matches!(
            read_numeric_csv(&empty),
            Err(ValidationError::NoRows { .. })
        ));
        for p in [bad, ragged, empty] {
            std::fs::remove_file(p).ok();
        }
    }
}
