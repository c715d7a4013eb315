//! Small helpers: the workspace root, numbers of a JSON value by parameter path, interpolation.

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

/// Linear interpolation of a sampled series at `t` (clamped at the ends).
pub fn interp(ts: &[f64], ys: &[f64], t: f64) -> Option<f64> {
    if ts.is_empty() || ts.len() != ys.len() {
        return None;
    }
    if t <= ts[0] {
        return Some(ys[0]);
    }
    let last = ts.len() - 1;
    if t >= ts[last] {
        return Some(ys[last]);
    }
    let i = ts.partition_point(|&x| x <= t);
    let (t0, t1, y0, y1) = (ts[i - 1], ts[i], ys[i - 1], ys[i]);
    if t1 <= t0 {
        return Some(y1);
    }
    Some(y0 + (y1 - y0) * (t - t0) / (t1 - t0))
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

    #[test]
    fn interpolation() {
        let ts = [0.0, 1.0, 2.0];
        let ys = [0.0, 10.0, 30.0];
        assert_eq!(interp(&ts, &ys, 1.5), Some(20.0));
        assert_eq!(interp(&ts, &ys, -1.0), Some(0.0));
        assert_eq!(interp(&ts, &ys, 3.0), Some(30.0));
    }
}
