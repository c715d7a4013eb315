//! Output directories that hold one run's results and nothing stale.
//!
//! A run or a study never writes into `--out` directly. [`Staging::begin`] creates a temporary
//! directory beside it (`.<out>.edl-tmp-<pid>`, same parent, hence the same file system); the
//! writers fill that; [`Staging::commit`] then renames each file into `--out` and removes the
//! files that an earlier edl run listed in `--out/.edl-outputs` but this one did not write
//! (a grid's `feasible.csv` after a Monte Carlo, a shard's `shard.json` after a full study),
//! and writes the new list. Files of other origin in `--out` are never touched.
//!
//! - A run that fails (simulation error, full disk) before the commit leaves `--out` as it was:
//!   the staging directory is removed when the [`Staging`] is dropped.
//! - SIGINT: the CLI's handler calls [`remove_temporaries`], which removes every staging
//!   directory of the process and makes a commit in progress fail.
//! - A killed run leaves its staging directory (and, from older versions, `.<file>.tmp-<pid>`
//!   files inside `--out`): [`Staging::begin`] removes those of processes no longer alive.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::StudyError;
use crate::output::write_atomic;

/// The list of files an edl run wrote into its output directory (one name a line).
pub const MANIFEST: &str = ".edl-outputs";

/// Staging directories of this process, removed by [`remove_temporaries`].
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Set by [`remove_temporaries`]: no commit may start or finish afterwards.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Removes every staging directory of this process (for a SIGINT handler) and makes every
/// later [`Staging::commit`] fail, so that an interrupted run leaves `--out` as it was.
pub fn remove_temporaries() {
    INTERRUPTED.store(true, Ordering::SeqCst);
    let dirs = match TEMPORARIES.lock() {
        Ok(mut list) => std::mem::take(&mut *list),
        Err(poisoned) => std::mem::take(&mut *poisoned.into_inner()),
    };
    for dir in dirs {
        remove_dir_retrying(&dir);
    }
}

/// Worker threads may still create files while the directory is removed: retry a few times.
fn remove_dir_retrying(dir: &Path) {
    for _ in 0..5 {
        if fs::remove_dir_all(dir).is_ok() || !dir.exists() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

fn register(dir: &Path) {
    if let Ok(mut list) = TEMPORARIES.lock() {
        list.push(dir.to_path_buf());
    }
}

fn unregister(dir: &Path) {
    if let Ok(mut list) = TEMPORARIES.lock() {
        list.retain(|d| d != dir);
    }
}

/// Whether process `pid` is alive (Linux `/proc`; elsewhere every other process counts as
/// gone, so leftovers are always removed).
fn alive(pid: u32) -> bool {
    pid == std::process::id()
        || (Path::new("/proc/self").exists() && Path::new(&format!("/proc/{pid}")).exists())
}

/// The pid at the end of `name` after `prefix`, if the rest is all digits.
fn pid_after(name: &str, prefix: &str) -> Option<u32> {
    name.strip_prefix(prefix)
        .filter(|rest| !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit()))
        .and_then(|rest| rest.parse().ok())
}

/// (parent, name) of an output directory path; `.`, `..` and paths ending in them are
/// resolved against the file system first.
fn split(out: &Path) -> Result<(PathBuf, String), StudyError> {
    let resolved = match out.file_name() {
        Some(_) => out.to_path_buf(),
        None => fs::canonicalize(out).map_err(|e| StudyError::io(out, e))?,
    };
    let name = resolved
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| {
            StudyError::io(
                out,
                std::io::Error::other("an output directory needs a name (not the root)"),
            )
        })?;
    let parent = resolved
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    Ok((parent, name))
}

/// A staging directory for the outputs of one run (see the module docs).
#[derive(Debug)]
pub struct Staging {
    out: PathBuf,
    tmp: PathBuf,
    committed: bool,
}

impl Staging {
    /// Removes the leftovers of killed runs beside and inside `out`, and creates a fresh
    /// staging directory beside `out`.
    pub fn begin(out: &Path) -> Result<Self, StudyError> {
        let (parent, name) = split(out)?;
        fs::create_dir_all(&parent).map_err(|e| StudyError::io(&parent, e))?;
        remove_leftovers(&parent, &name, out);
        let tmp = parent.join(format!(".{name}.edl-tmp-{}", std::process::id()));
        if tmp.exists() {
            remove_dir_retrying(&tmp);
        }
        fs::create_dir(&tmp).map_err(|e| StudyError::io(&tmp, e))?;
        register(&tmp);
        Ok(Staging {
            out: out.to_path_buf(),
            tmp,
            committed: false,
        })
    }

    /// The directory to write the outputs into.
    pub fn dir(&self) -> &Path {
        &self.tmp
    }

    /// Moves the staged files into `--out`, removes the stale files of earlier runs listed in
    /// its manifest, writes the new manifest and removes the staging directory.
    pub fn commit(mut self) -> Result<(), StudyError> {
        let interrupted = || {
            StudyError::io(
                &self.out,
                std::io::Error::new(std::io::ErrorKind::Interrupted, "interrupted"),
            )
        };
        if INTERRUPTED.load(Ordering::SeqCst) {
            return Err(interrupted());
        }
        fs::create_dir_all(&self.out).map_err(|e| StudyError::io(&self.out, e))?;
        let mut written = BTreeSet::new();
        let entries = fs::read_dir(&self.tmp).map_err(|e| StudyError::io(&self.tmp, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| StudyError::io(&self.tmp, e))?;
            written.insert(entry.file_name().to_string_lossy().into_owned());
        }
        for name in &written {
            if INTERRUPTED.load(Ordering::SeqCst) {
                return Err(interrupted());
            }
            let to = self.out.join(name);
            fs::rename(self.tmp.join(name), &to).map_err(|e| StudyError::io(&to, e))?;
        }
        let manifest = self.out.join(MANIFEST);
        if let Ok(previous) = fs::read_to_string(&manifest) {
            for stale in previous.lines() {
                // Only plain file names of our own list; never a path that leaves `--out`.
                let plain = !stale.is_empty()
                    && !stale.contains(['/', '\\'])
                    && stale != "."
                    && stale != ".."
                    && stale != MANIFEST;
                if plain && !written.contains(stale) {
                    let _ = fs::remove_file(self.out.join(stale));
                }
            }
        }
        let list: String = written.iter().map(|n| format!("{n}\n")).collect();
        write_atomic(&manifest, list.as_bytes())?;
        remove_dir_retrying(&self.tmp);
        unregister(&self.tmp);
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            remove_dir_retrying(&self.tmp);
            unregister(&self.tmp);
        }
    }
}

/// Removes `.<name>.edl-tmp-<pid>` directories in `parent` and `.<file>.tmp-<pid>` files in
/// `out` whose process is gone (best effort: what cannot be removed is left).
fn remove_leftovers(parent: &Path, name: &str, out: &Path) {
    let staging_prefix = format!(".{name}.edl-tmp-");
    if let Ok(entries) = fs::read_dir(parent) {
        for entry in entries.flatten() {
            let file = entry.file_name().to_string_lossy().into_owned();
            if pid_after(&file, &staging_prefix).is_some_and(|pid| !alive(pid)) {
                remove_dir_retrying(&entry.path());
            }
        }
    }
    if let Ok(entries) = fs::read_dir(out) {
        for entry in entries.flatten() {
            let file = entry.file_name().to_string_lossy().into_owned();
            let pid = file
                .strip_prefix('.')
                .and_then(|f| f.rfind(".tmp-").map(|at| &f[at..]))
                .and_then(|tail| pid_after(tail, ".tmp-"));
            if pid.is_some_and(|pid| !alive(pid)) && entry.path().is_file() {
                let _ = fs::remove_file(entry.path());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("edl-staging-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .map(|r| {
                r.flatten()
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }

    #[test]
    fn commit_replaces_own_stale_files_and_keeps_others() {
        let root = temp("commit");
        let out = root.join("out");
        fs::create_dir_all(&out).unwrap();
        fs::write(out.join("notes.txt"), "mine").unwrap();
        // A killed earlier run: a staging directory of a dead process, a partial file inside.
        fs::create_dir_all(root.join(".out.edl-tmp-4000000000")).unwrap();
        fs::write(out.join(".runs.csv.tmp-4000000001"), "partial").unwrap();
        let s = Staging::begin(&out).unwrap();
        fs::write(s.dir().join("feasible.csv"), "1").unwrap();
        fs::write(s.dir().join("runs.csv"), "1").unwrap();
        s.commit().unwrap();
        assert_eq!(
            names(&out),
            [".edl-outputs", "feasible.csv", "notes.txt", "runs.csv"]
        );
        assert_eq!(names(&root), ["out"]);
        let s = Staging::begin(&out).unwrap();
        fs::write(s.dir().join("runs.csv"), "2").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&out), [".edl-outputs", "notes.txt", "runs.csv"]);
        assert_eq!(fs::read_to_string(out.join("runs.csv")).unwrap(), "2");
        // A failed run (dropped before its commit) leaves the previous results complete.
        let s = Staging::begin(&out).unwrap();
        fs::write(s.dir().join("runs.csv"), "3").unwrap();
        drop(s);
        assert_eq!(fs::read_to_string(out.join("runs.csv")).unwrap(), "2");
        assert_eq!(names(&root), ["out"]);
        let _ = fs::remove_dir_all(&root);
    }
}
