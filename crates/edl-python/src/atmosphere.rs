//! `edl.us76` and `edl.atmosphere`: atmospheres evaluated over numpy arrays of altitudes.
//!
//! The model is the case file's `atmosphere` field in its JSON shape (`"Us76"`,
//! `{"Exponential": {...}}`, `{"Table": {"path": ...}}`, `{"Constant": {...}}`,
//! `{"Sounding": {"path": ..., ...}}`), loaded by `edl_atmos::AtmosphereModel::load` with files
//! relative to `base_dir`, and evaluated by `Atmosphere::state` at each geometric altitude
//! [m]: the same code a run uses. The result is a dict of float64 arrays named like the
//! columns of `edl atmosphere`: altitude_m, temperature_K, pressure_Pa, density_kg_m3,
//! speed_of_sound_m_s, dynamic_viscosity_Pa_s (NaN where the model does not define it: US76
//! above 86 km), molar_mass_kg_mol. The Python wrapper hands over a private copy of the altitudes, so
//! no Python thread can change them while the GIL is released; the evaluation is split over the rayon pool in
//! chunks of [`CHUNK`] altitudes. An altitude outside the model's range (or NaN) raises
//! `ValueError` naming the first such position and the model's message.

use std::path::PathBuf;

use edl_atmos::{Atmosphere, AtmosphereModel, LoadedAtmosphere};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use serde::Deserialize;

use crate::errors::argument_error;

/// Altitudes per parallel work item.
pub const CHUNK: usize = 16_384;

/// The seven output columns, in `edl atmosphere`'s order.
pub const COLUMNS: [&str; 7] = [
    "altitude_m",
    "temperature_K",
    "pressure_Pa",
    "density_kg_m3",
    "speed_of_sound_m_s",
    "dynamic_viscosity_Pa_s",
    "molar_mass_kg_mol",
];

/// Evaluates `model` at every altitude into the six output columns (each as long as
/// `altitudes`); Err: (position, message) of the first failure.
fn evaluate(
    model: &LoadedAtmosphere,
    altitudes: &[f64],
    columns: [&mut [f64]; 6],
) -> Result<(), (usize, String)> {
    let [t, p, rho, a, mu, m] = columns;
    t.par_chunks_mut(CHUNK)
        .zip(p.par_chunks_mut(CHUNK))
        .zip(rho.par_chunks_mut(CHUNK))
        .zip(a.par_chunks_mut(CHUNK))
        .zip(mu.par_chunks_mut(CHUNK))
        .zip(m.par_chunks_mut(CHUNK))
        .zip(altitudes.par_chunks(CHUNK))
        .enumerate()
        .try_for_each(|(c, ((((((t, p), rho), a), mu), m), z))| {
            for (i, &altitude) in z.iter().enumerate() {
                let s = model
                    .state(altitude)
                    .map_err(|e| (c * CHUNK + i, e.to_string()))?;
                t[i] = s.temperature_k;
                p[i] = s.pressure_pa;
                rho[i] = s.density_kg_m3;
                a[i] = s.speed_of_sound_m_s;
                mu[i] = s.dynamic_viscosity_pa_s.unwrap_or(f64::NAN);
                m[i] = s.molar_mass_kg_mol;
            }
            Ok(())
        })
}

/// The output arrays are allocated by numpy (which asks the kernel for huge pages for large
/// arrays: fewer page faults than fresh Rust vectors) and filled in place with the GIL
/// released; the altitudes array is the caller's private copy (the Python wrapper makes it).
fn profile<'py>(
    py: Python<'py>,
    model: LoadedAtmosphere,
    altitudes_m: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = altitudes_m.len();
    let arrays: Vec<Bound<'py, PyArray1<f64>>> = (0..6)
        .map(|_| PyArray1::<f64>::zeros(py, n, false))
        .collect();
    let mut guards = arrays
        .iter()
        .map(|a| {
            a.try_readwrite()
                .map_err(|e| PyValueError::new_err(e.to_string()))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let altitudes = altitudes_m.as_slice()?;
    {
        let mut slices = guards.iter_mut().map(|g| g.as_slice_mut());
        let mut next = || -> PyResult<&mut [f64]> {
            slices
                .next()
                .ok_or_else(|| PyValueError::new_err("six output columns"))?
                .map_err(PyErr::from)
        };
        let columns = [next()?, next()?, next()?, next()?, next()?, next()?];
        py.detach(|| evaluate(&model, altitudes, columns))
            .map_err(|(i, m)| {
                PyValueError::new_err(format!(
                    "altitude_m[{i}] = {}: {m}",
                    edl_core::limits::format_number(altitudes[i])
                ))
            })?;
    }
    drop(guards);
    let d = PyDict::new(py);
    d.set_item(COLUMNS[0], altitudes_m.as_any())?;
    for (name, array) in COLUMNS[1..].iter().zip(arrays) {
        d.set_item(*name, array)?;
    }
    Ok(d)
}

/// The US Standard Atmosphere 1976 at each geometric altitude [m] of a 1-D float64 array
/// (−5 km to 1000 km).
#[pyfunction]
#[pyo3(name = "_us76")]
pub fn us76<'py>(
    py: Python<'py>,
    altitudes_m: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    profile(
        py,
        LoadedAtmosphere::Us76(edl_atmos::Us76::new()),
        altitudes_m,
    )
}

/// Any case-file atmosphere model (its JSON shape) at each altitude of a 1-D float64 array.
#[pyfunction]
#[pyo3(name = "_atmosphere", signature = (model, altitudes_m, base_dir=None))]
pub fn atmosphere<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    altitudes_m: PyReadonlyArray1<'py, f64>,
    base_dir: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let value = crate::json::from_python(model)
        .map_err(|e| argument_error(py, "model", e.value(py).to_string()))?;
    let spec = AtmosphereModel::deserialize(&value)
        .map_err(|e| argument_error(py, "model", format!("not an atmosphere model: {e}")))?;
    let loaded = py
        .detach(|| spec.load(base_dir.as_deref()))
        .map_err(|e| argument_error(py, "model", e.to_string()))?;
    profile(py, loaded, altitudes_m)
}
