//! Metrics: the numeric leaves of a run's summary (summary.json), flattened to named numbers.
//!
//! Naming (fixed, scripts rely on it):
//! - object fields are joined with `.`: `landing.speed_m_s`, `max_speed.altitude_m`;
//! - an element of an array of objects that carry a string field `name` is written
//!   `[name]`: `stages[main].peak_force.force_N`, `stages[drogue].envelope.pass`;
//!   other array elements are written by index: `windows[0].frequency_Hz`;
//! - numbers are taken as they are; booleans become 1 (true) and 0 (false) and are marked as
//!   *checks* (an envelope check passes when its metric is 1); strings and nulls are skipped
//!   (a null metric is absent from that run, an empty cell in runs.csv).
//!
//! Metrics come in the order of the summary's JSON keys (alphabetical within each object, as
//! serde_json's default map keeps them), arrays in element order.
//!
//! A metric can be given to constraints and objectives by its name. In parameter paths the
//! selector is `[name=main]` (or the short `[main]`); in metric names it is always `[main]`.

use serde_json::Value;

/// One flattened summary value.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// The metric's name (see the module docs for the naming).
    pub name: String,
    /// Its value (booleans as 0/1).
    pub value: f64,
    /// Whether the value came from a boolean (a pass/fail check).
    pub is_check: bool,
}

/// Flattens a summary value into its metrics, in document order.
pub fn flatten(summary: &Value) -> Vec<Metric> {
    let mut out = Vec::new();
    visit(summary, &mut |name, value, is_check| {
        out.push(Metric {
            name: name.to_string(),
            value,
            is_check,
        });
    });
    out
}

/// Calls `f(name, value, is_check)` for each metric of a summary value, in document order:
/// the metrics of [`flatten`] without a `String` per metric (the name is lent for the call;
/// a study reduces each run to its table's columns this way, [`crate::columns::Schema`]).
pub fn visit(summary: &Value, f: &mut dyn FnMut(&str, f64, bool)) {
    walk(summary, &mut String::new(), f);
}

fn walk(v: &Value, name: &mut String, f: &mut dyn FnMut(&str, f64, bool)) {
    match v {
        Value::Number(n) => {
            if let Some(x) = n.as_f64().filter(|x| x.is_finite()) {
                f(name, x, false);
            }
        }
        Value::Bool(b) => f(name, f64::from(u8::from(*b)), true),
        Value::Object(map) => {
            for (k, child) in map {
                let len = name.len();
                if !name.is_empty() {
                    name.push('.');
                }
                name.push_str(k);
                walk(child, name, f);
                name.truncate(len);
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                let len = name.len();
                match child.get("name") {
                    Some(Value::String(label)) => {
                        name.push('[');
                        name.push_str(label);
                        name.push(']');
                    }
                    _ => {
                        name.push('[');
                        name.push_str(&i.to_string());
                        name.push(']');
                    }
                }
                walk(child, name, f);
                name.truncate(len);
            }
        }
        Value::String(_) | Value::Null => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn flatten_names_and_checks() {
        let s = json!({
            "landing": {"speed_m_s": 14.2, "range_m": 1200.0},
            "max_mach": 2.5,
            "stages": [
                {"name": "drogue", "peak_force": {"force_N": 5000.0}, "envelope": {"pass": true}},
                {"name": "main", "peak_force": {"force_N": 9000.0}, "envelope": {"pass": false}, "note": "x", "t": null}
            ],
            "windows": [{"frequency_Hz": 0.04}],
            "series": [1.0, 2.0]
        });
        let m = flatten(&s);
        let names: Vec<&str> = m.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "landing.range_m",
                "landing.speed_m_s",
                "max_mach",
                "series[0]",
                "series[1]",
                "stages[drogue].envelope.pass",
                "stages[drogue].peak_force.force_N",
                "stages[main].envelope.pass",
                "stages[main].peak_force.force_N",
                "windows[0].frequency_Hz",
            ]
        );
        let pass_main = m
            .iter()
            .find(|m| m.name == "stages[main].envelope.pass")
            .unwrap();
        assert_eq!((pass_main.value, pass_main.is_check), (0.0, true));
        assert!(!m[0].is_check);
        assert_eq!(m[1].value, 14.2);
    }
}
