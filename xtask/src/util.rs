//! Small helpers: workspace paths, data-set variables, numeric CSV files, JSON paths.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde_json::Value;

/// The workspace root (the parent of xtask/).
pub fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .map_or_else(|| here.to_path_buf(), Path::to_path_buf)
}

/// One step of a path like `stages[0].deploy.time_s`.
#[derive(Debug, PartialEq)]
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

fn parse_path(path: &str) -> Result<Vec<Step<'_>>> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            steps.push(Step::Key(key));
        }
        while let Some(r) = rest.strip_prefix('[') {
            let Some(end) = r.find(']') else {
                bail!("unclosed `[` in path `{path}`");
            };
            let index: usize = r[..end]
                .parse()
                .with_context(|| format!("bad index in path `{path}`"))?;
            steps.push(Step::Index(index));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            bail!("bad path `{path}`");
        }
    }
    Ok(steps)
}

/// The value at `path` in a JSON document, if present.
pub fn json_get<'a>(value: &'a Value, path: &str) -> Option<&'a Value> {
    let steps = parse_path(path).ok()?;
    let mut v = value;
    for s in steps {
        v = match s {
            Step::Key(k) => v.get(k)?,
            Step::Index(i) => v.get(i)?,
        };
    }
    Some(v)
}

/// The number at `path`, if present and numeric.
pub fn json_f64(value: &Value, path: &str) -> Option<f64> {
    json_get(value, path).and_then(Value::as_f64)
}

/// Replaces (or inserts, for an object key) the value at `path`.
pub fn json_set(value: &mut Value, path: &str, new: Value) -> Result<()> {
    let steps = parse_path(path)?;
    let Some((last, init)) = steps.split_last() else {
        bail!("empty path");
    };
    let mut v = value;
    for s in init {
        v = match s {
            Step::Key(k) => v
                .get_mut(*k)
                .with_context(|| format!("path `{path}`: no key `{k}`"))?,
            Step::Index(i) => v
                .get_mut(*i)
                .with_context(|| format!("path `{path}`: no index {i}"))?,
        };
    }
    match last {
        Step::Key(k) => {
            let obj = v
                .as_object_mut()
                .with_context(|| format!("path `{path}`: not an object before `{k}`"))?;
            obj.insert((*k).to_string(), new);
        }
        Step::Index(i) => {
            let slot = v
                .get_mut(*i)
                .with_context(|| format!("path `{path}`: no index {i}"))?;
            *slot = new;
        }
    }
    Ok(())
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
    fn json_paths() {
        let v: Value = serde_json::json!({"stages": [{"deploy": {"time_s": 3.5}}], "a": 1.0});
        assert_eq!(json_f64(&v, "stages[0].deploy.time_s"), Some(3.5));
        assert_eq!(json_f64(&v, "a"), Some(1.0));
        assert_eq!(json_f64(&v, "stages[1].deploy.time_s"), None);
        let mut w = v.clone();
        json_set(&mut w, "stages[0].deploy.time_s", serde_json::json!(4.0)).unwrap_or(());
        assert_eq!(json_f64(&w, "stages[0].deploy.time_s"), Some(4.0));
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
