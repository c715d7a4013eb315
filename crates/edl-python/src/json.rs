//! Conversion between JSON values (serde_json) and Python objects.
//!
//! JSON → Python: object → dict (keys in the value's order), array → list, number → int when
//! it is an integer in the value (u64 or i64) and float otherwise, string → str, bool → bool,
//! null → None.
//!
//! Python → JSON: dict (str keys) → object, list or tuple → array, bool → bool (tested before
//! int: a Python bool is an int), an object with `__index__` (int, numpy integers) → integer,
//! float (and numpy floats) → number, str → string, None → null; an object with `tolist`
//! (a numpy array) is converted through it. A non-finite float, a non-str key, any other type
//! and nesting deeper than [`MAX_DEPTH`] are errors naming the path (`$.stages[0].area_m2`),
//! never a crash.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};

/// Deepest nesting accepted from Python (cases nest a few levels; a cycle would not end).
pub const MAX_DEPTH: usize = 128;

/// The Python object of a JSON value.
pub fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// The JSON value of a Python object (see the module documentation).
pub fn from_python(object: &Bound<'_, PyAny>) -> PyResult<Value> {
    convert(object, "$", 0)
}

fn convert(object: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<Value> {
    if depth > MAX_DEPTH {
        return Err(PyTypeError::new_err(format!(
            "{path}: nested deeper than {MAX_DEPTH} levels"
        )));
    }
    if object.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = object.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if let Ok(s) = object.cast::<PyString>() {
        return Ok(Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(dict) = object.cast::<PyDict>() {
        let mut map = Map::new();
        for (k, v) in dict.iter() {
            let key = k.cast::<PyString>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{path}: a key is not a str: {}",
                    k.repr().map_or_else(|_| "?".to_string(), |r| r.to_string())
                ))
            })?;
            let key = key.to_cow()?.into_owned();
            let value = convert(&v, &format!("{path}.{key}"), depth + 1)?;
            map.insert(key, value);
        }
        return Ok(Value::Object(map));
    }
    if object.is_instance_of::<PyList>() || object.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in object.try_iter()?.enumerate() {
            items.push(convert(&item?, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(Value::Array(items));
    }
    if object.hasattr("__index__")? {
        if let Ok(i) = object.extract::<i64>() {
            return Ok(Value::from(i));
        }
        if let Ok(u) = object.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return Err(PyTypeError::new_err(format!(
            "{path}: the integer {} does not fit in 64 bits",
            object.repr()?
        )));
    }
    if let Ok(x) = object.extract::<f64>() {
        return Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| PyTypeError::new_err(format!("{path}: {x} is not a finite number")));
    }
    if object.hasattr("tolist")? {
        let list = object.call_method0("tolist")?;
        if !list.is(object) {
            return convert(&list, path, depth + 1);
        }
    }
    Err(PyTypeError::new_err(format!(
        "{path}: cannot hold a {} (use dict, list, str, int, float, bool or None)",
        object.get_type().name()?
    )))
}
