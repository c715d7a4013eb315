//! Tables of named columns (a trajectory, events, runs) as Python dicts of numpy arrays.
//!
//! Numeric columns become 1-D float64 numpy arrays that take over the Rust vector without a
//! copy; text columns become lists of str (a column of few distinct values, ParSim's `phase`,
//! shares one str object per value). The dict keeps the column order of the CSV file
//! the simulator writes.

use edl_study::in_memory::Column;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

/// A dict `{name: column}` in column order.
pub fn to_dict<'py>(
    py: Python<'py>,
    columns: Vec<(String, Column)>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, column) in columns {
        set_column(&dict, &name, column)?;
    }
    Ok(dict)
}

/// `dict[name] = column` as a numpy array or a list of str.
pub fn set_column<'py>(dict: &Bound<'py, PyDict>, name: &str, column: Column) -> PyResult<()> {
    let py = dict.py();
    match column {
        Column::Numbers(v) => dict.set_item(name, PyArray1::from_vec(py, v)),
        Column::Text(v) => dict.set_item(name, PyList::new(py, v)?),
        Column::Labels(labels, codes) => {
            // One str object per distinct value, shared by the rows.
            let labels: Vec<Bound<'py, PyString>> =
                labels.iter().map(|l| PyString::new(py, l)).collect();
            let rows = codes.iter().filter_map(|&c| labels.get(c as usize));
            dict.set_item(name, PyList::new(py, rows)?)
        }
    }
}

/// `pandas.DataFrame(dict)`; an ImportError naming the package when pandas is missing.
pub fn to_pandas<'py>(py: Python<'py>, dict: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let pandas = py.import("pandas").map_err(|_| {
        pyo3::exceptions::PyImportError::new_err("to_pandas() needs pandas: pip install pandas")
    })?;
    pandas.getattr("DataFrame")?.call1((dict,))
}
