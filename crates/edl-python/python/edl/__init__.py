"""edl: entry, descent and landing simulation from Python.

A thin layer over the Rust crates of edl (the same code as the ``edl`` command line):

- ``load_case(path)``, ``case_from_dict(d)``, ``Case.to_dict()``: cases;
- ``run(case)`` -> ``RunResult`` with ``.trajectory`` and ``.events`` (dicts of numpy
  arrays), ``.summary`` (summary.json's content), ``.to_pandas()``, ``.write(dir)``;
- ``study(path_or_dict, threads=None, runs=None, progress=True, out=None)`` ->
  ``StudyResult`` with ``.runs``, ``.statistics``, ``.sensitivity``, ``.violations``,
  ``.landing`` (dicts of numpy arrays) and ``.to_pandas(table)``; Ctrl-C interrupts it;
- ``us76(altitudes_m)`` and ``atmosphere(model, altitudes_m)``: atmospheres over arrays;
- ``CaseError`` (bad input: ``file``, ``line``, ``column``, ``field``, ``message``) and
  ``RunError`` (a run that failed).

The GIL is released during runs, studies and atmosphere evaluations.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _edl
from ._edl import (
    Case,
    CaseError,
    RunError,
    RunResult,
    StudyResult,
    __version__,
    case_from_dict,
    load_case,
    run,
    study,
)

__all__ = [
    "Case",
    "CaseError",
    "RunError",
    "RunResult",
    "StudyResult",
    "__version__",
    "atmosphere",
    "case_from_dict",
    "load_case",
    "run",
    "study",
    "us76",
]


def _reshape(columns: Dict[str, np.ndarray], shape: tuple) -> Dict[str, Any]:
    """Gives every column the shape of the altitudes (a 0-d input gives floats)."""
    if shape == ():
        return {name: float(column[0]) for name, column in columns.items()}
    if len(shape) == 1:
        return columns
    return {name: column.reshape(shape) for name, column in columns.items()}


def _altitudes(altitudes_m: Any) -> tuple:
    """A private, contiguous float64 copy of the altitudes (the evaluation runs without the
    GIL, so no other thread may hold the array), and their shape."""
    z = np.array(altitudes_m, dtype=np.float64, copy=True)
    return z.reshape(-1), z.shape


def us76(altitudes_m: Any) -> Dict[str, Any]:
    """The US Standard Atmosphere 1976 at geometric altitudes [m] (-5 km to 1000 km).

    ``altitudes_m``: a number, a sequence or a numpy array of any shape. Returns a dict of
    arrays of that shape (floats for a number): ``altitude_m``, ``temperature_K``,
    ``pressure_Pa``, ``density_kg_m3``, ``speed_of_sound_m_s``, ``dynamic_viscosity_Pa_s``
    (NaN above 86 km, where the standard does not define it) and ``molar_mass_kg_mol``; the
    columns of ``edl atmosphere``. Raises ``ValueError`` for an altitude out of range or NaN.
    """
    z, shape = _altitudes(altitudes_m)
    return _reshape(_edl._us76(z), shape)


def atmosphere(
    model: Union[str, Dict[str, Any]],
    altitudes_m: Any,
    base_dir: Optional[Union[str, os.PathLike]] = None,
) -> Dict[str, Any]:
    """Any atmosphere of a case file at geometric altitudes [m], like ``us76``.

    ``model`` is the case's ``atmosphere`` field as ``Case.to_dict()`` shows it: ``"Us76"``,
    ``{"Exponential": {"surface_density_kg_m3": ..., "scale_height_m": ...,
    "temperature_k": ...}}``, ``{"Constant": {"density_kg_m3": ..., "speed_of_sound_m_s":
    ...}}``, ``{"Table": {"path": ...}}`` or ``{"Sounding": {"path": ..., "format": "Auto",
    "blending_height_m": 10000.0}}``; file paths are relative to ``base_dir`` (default: the
    working directory). Raises ``CaseError`` for a bad model, ``ValueError`` for an altitude
    outside its range.
    """
    z, shape = _altitudes(altitudes_m)
    return _reshape(_edl._atmosphere(model, z, base_dir), shape)
