//! Replacing a whole value of a case by path: a structure or an enum variant, not only a
//! number.
//!
//! A study's parameters are numbers (or strings) addressed by [`ParamPath`]; a validation
//! variant (`cargo xtask validate` reruns a case with, say, another opening model) replaces a
//! whole sub-value, `stages[0].inflation` by `{"FillTime": {...}}`. The path is written as a
//! parameter path but may use only keys and indices (`a.b[0].c`): the replaced value must
//! exist (its key is there, its index within the list), since a missing field would be a typo
//! that serde's defaults would silently hide. Selectors (`[name=main]`), `[*]` and skipped
//! enum variants are refused: what they address depends on the value being replaced.

use serde_json::Value;

use crate::path::{ParamPath, PathError, Segment, nearest, numeric_leaves};

/// Replaces the value at `path` (keys and indices only) in `root` by `value`.
pub fn replace_value(root: &mut Value, path: &str, value: Value) -> Result<(), PathError> {
    let parsed = ParamPath::parse(path)?;
    // RFC 6901 JSON pointer: `/key/0/key`, with `~` and `/` escaped in keys.
    let mut pointer = String::new();
    for segment in parsed.segments() {
        match segment {
            Segment::Key(key) => {
                pointer.push('/');
                pointer.push_str(&key.replace('~', "~0").replace('/', "~1"));
            }
            Segment::Index(i) => {
                pointer.push('/');
                pointer.push_str(&i.to_string());
            }
            Segment::All | Segment::Select { .. } => {
                return Err(PathError::Syntax {
                    path: path.to_string(),
                    reason: "a replaced value is addressed by keys and indices only".into(),
                });
            }
        }
    }
    let suggestions = nearest(path, &numeric_leaves(root), 5);
    match root.pointer_mut(&pointer) {
        Some(slot) => {
            *slot = value;
            Ok(())
        }
        None => Err(PathError::Unknown {
            path: path.to_string(),
            missing: pointer,
            suggestions,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn replaces_structures_and_numbers() {
        let mut v = json!({"stages": [{"inflation": {"Paper": {}}, "area_m2": 2.0}], "a": 1});
        let fill = json!({"FillTime": {"fill_time_s": 0.5}});
        assert_eq!(
            replace_value(&mut v, "stages[0].inflation", fill.clone()),
            Ok(())
        );
        assert_eq!(v["stages"][0]["inflation"], fill);
        assert_eq!(replace_value(&mut v, "a", json!(1e-10)), Ok(()));
        assert_eq!(v["a"], json!(1e-10));
    }

    #[test]
    fn refuses_missing_values_and_selectors() {
        let mut v = json!({"stages": [{"name": "main", "area_m2": 2.0}]});
        let before = v.clone();
        assert!(matches!(
            replace_value(&mut v, "stages[1].area_m2", json!(1.0)),
            Err(PathError::Unknown { .. })
        ));
        let typo = replace_value(&mut v, "stages[0].area", json!(1.0));
        assert!(
            matches!(&typo, Err(PathError::Unknown { suggestions, .. }) if suggestions.contains(&"stages[name=main].area_m2".to_string())),
            "{typo:?}"
        );
        assert!(matches!(
            replace_value(&mut v, "stages[name=main].area_m2", json!(1.0)),
            Err(PathError::Syntax { .. })
        ));
        assert_eq!(v, before);
    }
}
