//! Atomic file writes: every output is written to a temporary file in its directory and
//! renamed into place, so that a reader never sees half a file; a large file (runs.csv) is
//! streamed into its temporary file ([`write_atomic_with`]).

use std::fs;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::error::StudyError;

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StudyError> {
    write_atomic_with(path, &mut |w| {
        w.write_all(bytes).map_err(|e| StudyError::io(path, e))
    })
}

/// Writes what `fill` writes (through a buffer) to `path`, through a temporary file in the
/// same directory and a rename; when `fill` fails, the temporary file is removed and `path`
/// is left as it was.
pub fn write_atomic_with(
    path: &Path,
    fill: &mut dyn FnMut(&mut dyn Write) -> Result<(), StudyError>,
) -> Result<(), StudyError> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let written = fs::File::create(&tmp)
        .map_err(|e| StudyError::io(&tmp, e))
        .and_then(|file| {
            let mut w = BufWriter::new(file);
            fill(&mut w)?;
            w.flush().map_err(|e| StudyError::io(&tmp, e))
        })
        .and_then(|()| fs::rename(&tmp, path).map_err(|e| StudyError::io(path, e)));
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written
}

/// Creates the output directory (and parents).
pub fn create_dir(dir: &Path) -> Result<(), StudyError> {
    fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))
}
