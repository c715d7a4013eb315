//! test
use pyo3::prelude::*;

#[pyfunction]
fn hello() -> i64 {
    1
}

#[pymodule]
fn _edl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(hello, m)?)?;
    Ok(())
}
