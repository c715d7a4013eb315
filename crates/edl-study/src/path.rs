//! Parameter paths: addressing one number inside a case by a path such as `body.mass_kg`,
//! `stages[0].area_m2`, `stages[name=main].trigger.altitude_m` or `initial.altitude_m`.
//!
//! A case is serialised to a [`serde_json::Value`]; a path walks that value:
//! - `key` selects a field of an object;
//! - `[3]` selects element 3 of an array (0-based);
//! - `[name=main]` selects the element of an array of objects whose field `name` is the string
//!   (or number) `main`; any field can be used (`[id=2]`), and `[main]` is short for `[name=main]`.
//!
//! Externally tagged enum variants (`trigger: Altitude(altitude_m: 3000.0)` in RON, which is
//! `{"Altitude": {"altitude_m": 3000.0}}` in JSON) may be named (`trigger.Altitude.altitude_m`)
//! or skipped (`trigger.altitude_m`): when a key is not found in an object that has exactly one
//! key starting with an upper-case letter, the walk descends into that variant.
//!
//! A path must end on a number, or on `[*]` after a list of numbers: `body.drag.tables[0].
//! cd_over_mach.y[*]` addresses the whole list as one parameter, a *scale factor* (nominal 1)
//! that multiplies every element (to disperse a drag table as a whole, say).
//!
//! A path may also end on a string, for a string-valued dispersion (`Choice` of strings, e.g.
//! `wind.Sounding.path`): [`ParamPath::get_text`], [`ParamPath::set_text`].
//!
//! An unknown or non-numeric path is an error that names it and
//! lists the nearest valid numeric paths by Levenshtein distance (the nearest string-valued
//! paths for a string parameter).

use std::fmt;

use serde_json::Value;

/// One step of a parameter path.
#[derive(Clone, Debug, PartialEq)]
pub enum Segment {
    /// An object field.
    Key(String),
    /// An array element by position.
    Index(usize),
    /// Every element of a list of numbers, scaled together (`[*]`, last segment only).
    All,
    /// The array element whose field `field` equals `value`.
    Select {
        /// The field compared (usually `name`).
        field: String,
        /// The value it must have (compared with strings and with numbers' text).
        value: String,
    },
}

/// A parsed parameter path.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamPath {
    text: String,
    segments: Vec<Segment>,
}

/// Why a path could not be parsed or resolved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// The text is not a path.
    #[error("`{path}` is not a valid parameter path: {reason}")]
    Syntax {
        /// The text given.
        path: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The path leads nowhere.
    #[error("unknown parameter `{path}` (no `{missing}` there){}", suggest(.suggestions))]
    Unknown {
        /// The path given.
        path: String,
        /// The first segment that was not found.
        missing: String,
        /// The nearest valid numeric paths.
        suggestions: Vec<String>,
    },
    /// The path leads to something other than a number.
    #[error("parameter `{path}` is {found}, not a number{}", suggest(.suggestions))]
    NotNumeric {
        /// The path given.
        path: String,
        /// What was found there (`an object`, `a string`, ...).
        found: String,
        /// The nearest valid numeric paths.
        suggestions: Vec<String>,
    },
    /// A string parameter's path leads to something other than a string.
    #[error("parameter `{path}` is {found}, not a string (the values of the Choice are strings){}", suggest(.suggestions))]
    NotText {
        /// The path given.
        path: String,
        /// What was found there (`a number`, `a structure`, ...).
        found: String,
        /// The nearest string-valued paths.
        suggestions: Vec<String>,
    },
}

fn describe(v: &Value) -> &'static str {
    match v {
        Value::Null => "null (an absent optional value)",
        Value::Bool(_) => "a boolean",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "a structure",
        Value::Number(_) => "a number",
    }
}

fn suggest(suggestions: &[String]) -> String {
    if suggestions.is_empty() {
        String::new()
    } else {
        format!("; nearest valid parameters: {}", suggestions.join(", "))
    }
}

impl fmt::Display for ParamPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

impl ParamPath {
    /// Parses a path.
    pub fn parse(text: &str) -> Result<Self, PathError> {
        let err = |reason: &str| PathError::Syntax {
            path: text.to_string(),
            reason: reason.to_string(),
        };
        let mut segments = Vec::new();
        let chars: Vec<char> = text.chars().collect();
        let mut i = 0;
        if chars.is_empty() {
            return Err(err("it is empty"));
        }
        let mut expect_key = true;
        while i < chars.len() {
            let c = chars[i];
            if c == '[' {
                let close = chars[i..]
                    .iter()
                    .position(|&c| c == ']')
                    .map(|p| p + i)
                    .ok_or_else(|| err("`[` without `]`"))?;
                let inner: String = chars[i + 1..close].iter().collect();
                let inner = inner.trim();
                if inner.is_empty() {
                    return Err(err("empty `[]`"));
                }
                if inner == "*" {
                    if close + 1 != chars.len() {
                        return Err(err("`[*]` must be the last segment"));
                    }
                    segments.push(Segment::All);
                } else if let Some((field, value)) = inner.split_once('=') {
                    let (field, value) = (field.trim(), value.trim().trim_matches('"'));
                    if field.is_empty() || !field.chars().all(is_ident_char) || value.is_empty() {
                        return Err(err("a selector must read `[field=value]`"));
                    }
                    segments.push(Segment::Select {
                        field: field.to_string(),
                        value: value.to_string(),
                    });
                } else if inner.chars().all(|c| c.is_ascii_digit()) {
                    let index = inner.parse::<usize>().map_err(|_| err("index too large"))?;
                    segments.push(Segment::Index(index));
                } else {
                    let value = inner.trim_matches('"');
                    segments.push(Segment::Select {
                        field: "name".to_string(),
                        value: value.to_string(),
                    });
                }
                i = close + 1;
                expect_key = false;
            } else if c == '.' {
                if expect_key {
                    return Err(err("a `.` must follow a field name or `]`"));
                }
                i += 1;
                expect_key = true;
            } else if is_ident_char(c) {
                if !expect_key {
                    return Err(err("a field name must follow a `.`"));
                }
                let start = i;
                while i < chars.len() && is_ident_char(chars[i]) {
                    i += 1;
                }
                segments.push(Segment::Key(chars[start..i].iter().collect()));
                expect_key = false;
            } else {
                return Err(err(&format!("unexpected character `{c}`")));
            }
        }
        if expect_key {
            return Err(err("it ends with `.`"));
        }
        Ok(Self {
            text: text.to_string(),
            segments,
        })
    }

    /// The text of the path as given.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Whether the path ends in `[*]` (a scale factor on a whole list).
    pub fn is_scale(&self) -> bool {
        self.segments.last() == Some(&Segment::All)
    }

    fn prefix(&self) -> &[Segment] {
        if self.is_scale() {
            &self.segments[..self.segments.len() - 1]
        } else {
            &self.segments
        }
    }

    /// The number at this path in `root` (1 for a `[*]` scale factor); errors name the path
    /// and suggest valid ones.
    pub fn get(&self, root: &Value) -> Result<f64, PathError> {
        let mut v = root;
        for (k, seg) in self.prefix().iter().enumerate() {
            v = step(v, seg).ok_or_else(|| self.unknown(root, k))?;
        }
        if self.is_scale() {
            return match v {
                Value::Array(items) if !items.is_empty() && items.iter().all(Value::is_number) => {
                    Ok(1.0)
                }
                _ => Err(PathError::NotNumeric {
                    path: self.text.clone(),
                    found: "`[*]` after something that is not a non-empty list of numbers".into(),
                    suggestions: nearest(&self.text, &numeric_leaves(root), 5),
                }),
            };
        }
        v.as_f64().ok_or_else(|| self.not_numeric(root, v))
    }

    /// The string at this path in `root` (not a `[*]` path); errors name the path and suggest
    /// the nearest string-valued paths.
    pub fn get_text<'a>(&self, root: &'a Value) -> Result<&'a str, PathError> {
        let suggestions = || nearest(&self.text, &text_leaves(root), 5);
        let mut v = root;
        for seg in &self.segments {
            v = step(v, seg).ok_or_else(|| PathError::Unknown {
                path: self.text.clone(),
                missing: seg_text(seg),
                suggestions: suggestions(),
            })?;
        }
        v.as_str().ok_or_else(|| PathError::NotText {
            path: self.text.clone(),
            found: describe(v).to_string(),
            suggestions: suggestions(),
        })
    }

    /// Replaces the string at this path (which must hold a string) by `text`.
    pub fn set_text(&self, root: &mut Value, text: &str) -> Result<(), PathError> {
        self.get_text(root)?;
        self.write_at(root, Value::String(text.to_string()))
    }

    /// Sets the number at this path in `root` (the path must lead to a number already); for a
    /// `[*]` path, multiplies every element of the list by `x`.
    pub fn set(&self, root: &mut Value, x: f64) -> Result<(), PathError> {
        // Resolve on a shared borrow first so that errors can describe the whole tree.
        self.get(root)?;
        let mut v = root;
        let non_finite = |x: f64| PathError::NotNumeric {
            path: self.text.clone(),
            found: format!(
                "being set to the non-finite value {}",
                edl_core::limits::format_number(x)
            ),
            suggestions: Vec::new(),
        };
        if self.is_scale() {
            for seg in self.prefix() {
                v = step_mut(v, seg).ok_or_else(|| PathError::Unknown {
                    path: self.text.clone(),
                    missing: String::new(),
                    suggestions: Vec::new(),
                })?;
            }
            if let Value::Array(items) = v {
                for item in items {
                    let y = item.as_f64().unwrap_or(f64::NAN) * x;
                    *item = serde_json::Number::from_f64(y)
                        .map(Value::Number)
                        .ok_or_else(|| non_finite(y))?;
                }
            }
            return Ok(());
        }
        let number = serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| non_finite(x))?;
        self.write_at(v, number)
    }

    /// Replaces the number at this path (not a `[*]` path) by `value`, any JSON number
    /// (an integer for an integer field such as `budget.max_steps`).
    pub fn set_json(&self, root: &mut Value, value: Value) -> Result<(), PathError> {
        self.get(root)?;
        self.write_at(root, value)
    }

    /// Writes `value` at this (resolved, not `[*]`) path.
    fn write_at(&self, root: &mut Value, value: Value) -> Result<(), PathError> {
        let missing = || PathError::Unknown {
            path: self.text.clone(),
            missing: String::new(),
            suggestions: Vec::new(),
        };
        if self.is_scale() {
            return Err(missing());
        }
        let mut v = root;
        for seg in &self.segments {
            v = step_mut(v, seg).ok_or_else(missing)?;
        }
        *v = value;
        Ok(())
    }

    /// The numbers of the list a `[*]` path addresses (None for other paths or on error).
    pub fn list_values(&self, root: &Value) -> Option<Vec<f64>> {
        if !self.is_scale() {
            return None;
        }
        let mut v = root;
        for seg in self.prefix() {
            v = step(v, seg)?;
        }
        v.as_array()?.iter().map(Value::as_f64).collect()
    }

    /// For a `[*]` path: writes `base[k] · x` into element k of the list (so that the result
    /// does not depend on what the list held before). Other paths: [`ParamPath::set`].
    pub fn set_scaled(&self, root: &mut Value, base: &[f64], x: f64) -> Result<(), PathError> {
        if !self.is_scale() {
            return self.set(root, x);
        }
        let missing = || PathError::Unknown {
            path: self.text.clone(),
            missing: String::new(),
            suggestions: Vec::new(),
        };
        let mut v = root;
        for seg in self.prefix() {
            v = step_mut(v, seg).ok_or_else(missing)?;
        }
        let items = v
            .as_array_mut()
            .filter(|a| a.len() == base.len())
            .ok_or_else(missing)?;
        for (item, b) in items.iter_mut().zip(base) {
            let y = b * x;
            *item = serde_json::Number::from_f64(y)
                .map(Value::Number)
                .ok_or_else(|| PathError::NotNumeric {
                    path: self.text.clone(),
                    found: format!(
                        "being set to the non-finite value {}",
                        edl_core::limits::format_number(y)
                    ),
                    suggestions: Vec::new(),
                })?;
        }
        Ok(())
    }

    fn unknown(&self, root: &Value, k: usize) -> PathError {
        PathError::Unknown {
            path: self.text.clone(),
            missing: seg_text(&self.segments[k]),
            suggestions: nearest(&self.text, &numeric_leaves(root), 5),
        }
    }

    fn not_numeric(&self, root: &Value, v: &Value) -> PathError {
        let found = describe(v);
        let candidates: Vec<String> = numeric_leaves(root)
            .into_iter()
            .filter(|p| p.starts_with(&self.text))
            .collect();
        let suggestions = if candidates.is_empty() {
            nearest(&self.text, &numeric_leaves(root), 5)
        } else {
            nearest(&self.text, &candidates, 5)
        };
        PathError::NotNumeric {
            path: self.text.clone(),
            found: found.to_string(),
            suggestions,
        }
    }
}

/// A segment as written in a path.
fn seg_text(seg: &Segment) -> String {
    match seg {
        Segment::Key(key) => key.clone(),
        Segment::Index(i) => format!("[{i}]"),
        Segment::All => "[*]".to_string(),
        Segment::Select { field, value } => format!("[{field}={value}]"),
    }
}

/// The single upper-case key of an externally tagged enum value, if `map` is one.
fn variant_key(map: &serde_json::Map<String, Value>) -> Option<&String> {
    if map.len() == 1 {
        map.keys()
            .next()
            .filter(|k| k.starts_with(|c: char| c.is_ascii_uppercase()))
    } else {
        None
    }
}

fn matches_selector(element: &Value, field: &str, value: &str) -> bool {
    match element.get(field) {
        Some(Value::String(s)) => s == value,
        Some(Value::Number(n)) => n.to_string() == value,
        _ => false,
    }
}

fn step<'a>(v: &'a Value, seg: &Segment) -> Option<&'a Value> {
    match (seg, v) {
        (Segment::Key(key), Value::Object(map)) => match map.get(key) {
            Some(next) => Some(next),
            None => variant_key(map).and_then(|tag| step(&map[tag], seg)),
        },
        (Segment::Index(i), Value::Array(items)) => items.get(*i),
        (Segment::Select { field, value }, Value::Array(items)) => {
            items.iter().find(|e| matches_selector(e, field, value))
        }
        (_, Value::Object(map)) => variant_key(map).and_then(|tag| step(&map[tag], seg)),
        _ => None,
    }
}

fn step_mut<'a>(v: &'a mut Value, seg: &Segment) -> Option<&'a mut Value> {
    match v {
        Value::Object(map) => {
            if let Segment::Key(key) = seg {
                if map.contains_key(key) {
                    return map.get_mut(key);
                }
            }
            let tag = variant_key(map)?.clone();
            step_mut(map.get_mut(&tag)?, seg)
        }
        Value::Array(items) => match seg {
            Segment::Index(i) => items.get_mut(*i),
            Segment::Select { field, value } => {
                items.iter_mut().find(|e| matches_selector(e, field, value))
            }
            Segment::Key(_) | Segment::All => None,
        },
        _ => None,
    }
}

/// Every numeric leaf of `root` as a path (enum variant tags skipped, array elements by index,
/// or by `[name]` where the elements have a string `name`), in document order.
pub fn numeric_leaves(root: &Value) -> Vec<String> {
    let mut out = Vec::new();
    collect_leaves(root, String::new(), &mut out, false);
    out
}

/// Every string leaf of `root` as a path (as [`numeric_leaves`]; a `name` field is a leaf too).
pub fn text_leaves(root: &Value) -> Vec<String> {
    let mut out = Vec::new();
    collect_leaves(root, String::new(), &mut out, true);
    out
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn collect_leaves(v: &Value, prefix: String, out: &mut Vec<String>, text: bool) {
    match v {
        Value::Number(_) if !text => out.push(prefix),
        Value::String(_) if text => out.push(prefix),
        Value::Object(map) => {
            if let Some(tag) = variant_key(map) {
                collect_leaves(&map[tag], prefix, out, text);
            } else {
                for (k, child) in map {
                    collect_leaves(child, join(&prefix, k), out, text);
                }
            }
        }
        Value::Array(items) => {
            if !text && items.len() > 1 && items.iter().all(Value::is_number) {
                out.push(format!("{prefix}[*]"));
            }
            for (i, child) in items.iter().enumerate() {
                let label = match child.get("name") {
                    Some(Value::String(name))
                        if name.chars().all(|c| is_ident_char(c) || c == '-') =>
                    {
                        format!("{prefix}[name={name}]")
                    }
                    _ => format!("{prefix}[{i}]"),
                };
                collect_leaves(child, label, out, text);
            }
        }
        _ => {}
    }
}

/// Levenshtein edit distance between two strings (by characters).
pub fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cost = usize::from(ca != cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The `count` candidates nearest to `target` by edit distance (ties in candidate order).
pub fn nearest(target: &str, candidates: &[String], count: usize) -> Vec<String> {
    let mut scored: Vec<(usize, usize, &String)> = candidates
        .iter()
        .enumerate()
        .map(|(i, c)| (levenshtein(target, c), i, c))
        .collect();
    scored.sort();
    scored
        .into_iter()
        .take(count)
        .map(|(_, _, c)| c.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn case() -> Value {
        json!({
            "body": {"mass_kg": 12.5, "diameter_m": 0.2, "name": "payload"},
            "initial": {"altitude_m": 30000.0},
            "stages": [
                {"name": "drogue", "area_m2": 1.5, "trigger": {"Altitude": {"altitude_m": 25000.0}}},
                {"name": "main", "area_m2": 20.0, "trigger": {"Altitude": {"altitude_m": 1000.0}}}
            ],
            "flag": true,
            "count": 3
        })
    }

    #[test]
    fn parse_segments() {
        let p = ParamPath::parse("stages[name=main].trigger.altitude_m").unwrap();
        assert_eq!(
            p.segments(),
            &[
                Segment::Key("stages".into()),
                Segment::Select {
                    field: "name".into(),
                    value: "main".into()
                },
                Segment::Key("trigger".into()),
                Segment::Key("altitude_m".into()),
            ]
        );
        let q = ParamPath::parse("stages[0].area_m2").unwrap();
        assert_eq!(q.segments()[1], Segment::Index(0));
        let r = ParamPath::parse("stages[main].area_m2").unwrap();
        assert_eq!(
            r.segments()[1],
            Segment::Select {
                field: "name".into(),
                value: "main".into()
            }
        );
        for bad in ["", ".a", "a.", "a..b", "a[", "a[]", "a b", "a[=x]", "a[0]b"] {
            assert!(ParamPath::parse(bad).is_err(), "{bad} should not parse");
        }
    }

    #[test]
    fn get_and_set() {
        let paths = [
            ("body.mass_kg", 12.5),
            ("stages[0].area_m2", 1.5),
            ("stages[name=main].trigger.altitude_m", 1000.0),
            ("stages[main].trigger.Altitude.altitude_m", 1000.0),
            ("initial.altitude_m", 30000.0),
            ("count", 3.0),
        ];
        for (p, x) in paths {
            let mut v = case();
            let p = ParamPath::parse(p).unwrap();
            assert_eq!(p.get(&v).unwrap(), x);
            p.set(&mut v, x * 2.0).unwrap();
            assert_eq!(p.get(&v).unwrap(), 2.0 * x);
        }
        let mut v = case();
        ParamPath::parse("stages[name=main].trigger.altitude_m")
            .unwrap()
            .set(&mut v, 4000.0)
            .unwrap();
        assert_eq!(
            v["stages"][1]["trigger"]["Altitude"]["altitude_m"],
            json!(4000.0)
        );
        assert_eq!(
            v["stages"][0]["trigger"]["Altitude"]["altitude_m"],
            json!(25000.0)
        );
    }

    #[test]
    fn errors_name_path_and_suggest() {
        let v = case();
        let e = ParamPath::parse("body.mas_kg")
            .unwrap()
            .get(&v)
            .unwrap_err();
        match &e {
            PathError::Unknown {
                path,
                missing,
                suggestions,
            } => {
                assert_eq!(path, "body.mas_kg");
                assert_eq!(missing, "mas_kg");
                assert_eq!(suggestions[0], "body.mass_kg");
            }
            other => panic!("unexpected {other:?}"),
        }
        assert!(e.to_string().contains("body.mass_kg"));
        let e = ParamPath::parse("stages[name=mian].area_m2")
            .unwrap()
            .get(&v)
            .unwrap_err();
        assert!(
            matches!(e, PathError::Unknown { ref missing, .. } if missing == "[name=mian]"),
            "{e}"
        );
        let e = ParamPath::parse("stages[5].area_m2")
            .unwrap()
            .get(&v)
            .unwrap_err();
        assert!(matches!(e, PathError::Unknown { .. }));
        let e = ParamPath::parse("body.name").unwrap().get(&v).unwrap_err();
        assert!(matches!(e, PathError::NotNumeric { .. }), "{e}");
        let e = ParamPath::parse("flag").unwrap().get(&v).unwrap_err();
        assert!(e.to_string().contains("a boolean"));
        let e = ParamPath::parse("body").unwrap().get(&v).unwrap_err();
        match e {
            PathError::NotNumeric { suggestions, .. } => {
                assert_eq!(suggestions, ["body.mass_kg", "body.diameter_m"])
            }
            other => panic!("unexpected {other:?}"),
        }
    }

    #[test]
    fn numeric_leaves_lists_all() {
        let leaves = numeric_leaves(&case());
        assert_eq!(
            leaves,
            [
                "body.diameter_m",
                "body.mass_kg",
                "count",
                "initial.altitude_m",
                "stages[name=drogue].area_m2",
                "stages[name=drogue].trigger.altitude_m",
                "stages[name=main].area_m2",
                "stages[name=main].trigger.altitude_m",
            ]
        );
        // Every listed leaf resolves.
        let v = case();
        for leaf in leaves {
            ParamPath::parse(&leaf).unwrap().get(&v).unwrap();
        }
    }

    #[test]
    fn scale_whole_list() {
        let mut v = json!({"drag": {"PerAlpha": {"tables": [{"cd": {"x": [0.0, 1.0], "y": [0.4, 0.8]}}]}}, "name": [1, "a"]});
        let p = ParamPath::parse("drag.tables[0].cd.y[*]").unwrap();
        assert!(p.is_scale());
        assert_eq!(p.get(&v).unwrap(), 1.0);
        p.set(&mut v, 1.5).unwrap();
        assert_eq!(
            v["drag"]["PerAlpha"]["tables"][0]["cd"]["y"],
            json!([0.4 * 1.5, 0.8 * 1.5])
        );
        assert!(numeric_leaves(&v).contains(&"drag.tables[0].cd.y[*]".to_string()));
        // set_scaled writes base · x whatever the list holds: reusing a working copy between
        // runs never compounds the factors.
        let base = p.list_values(&v).unwrap();
        p.set_scaled(&mut v, &base, 2.0).unwrap();
        p.set_scaled(&mut v, &base, 2.0).unwrap();
        assert_eq!(
            v["drag"]["PerAlpha"]["tables"][0]["cd"]["y"],
            json!([base[0] * 2.0, base[1] * 2.0])
        );
        assert!(ParamPath::parse("drag.tables[0].cd.y[*].z").is_err());
        assert!(matches!(
            ParamPath::parse("name[*]").unwrap().get(&v),
            Err(PathError::NotNumeric { .. })
        ));
        assert!(matches!(
            ParamPath::parse("drag.tables[0][*]").unwrap().get(&v),
            Err(PathError::NotNumeric { .. })
        ));
    }

    #[test]
    fn levenshtein_values() {
        assert_eq!(levenshtein("kitten", "sitting"), 3);
        assert_eq!(levenshtein("", "abc"), 3);
        assert_eq!(levenshtein("abc", "abc"), 0);
    }
}
