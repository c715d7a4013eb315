//! Small helpers: the workspace root, numbers of a JSON value by parameter path.

use std::path::{Path, PathBuf};

use edl_study::path::ParamPath;
use serde_json::Value;

/// The workspace root (the parent of xtask/).
pub fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .map_or_else(|| here.to_path_buf(), Path::to_path_buf)
}

/// The number at an edl-study parameter path (`stages[0].deploy.time_s`) of a JSON value
/// (a summary, a case), if there is one.
pub fn number_at(value: &Value, path: &str) -> Option<f64> {
    ParamPath::parse(path).ok()?.get(value).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_by_path() {
        let v: Value = serde_json::json!({"stages": [{"deploy": {"time_s": 3.5}}], "a": 1.0});
        assert_eq!(number_at(&v, "stages[0].deploy.time_s"), Some(3.5));
        assert_eq!(number_at(&v, "a"), Some(1.0));
        assert_eq!(number_at(&v, "stages[1].deploy.time_s"), None);
        assert_eq!(number_at(&v, "stages[0].deploy"), None);
    }
}
