"""Type stubs of the compiled module edl._edl (re-exported by the edl package)."""

import os
import pathlib
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, os.PathLike]
_Columns = Dict[str, Union[npt.NDArray[np.float64], npt.NDArray[np.int64], List[str]]]

class CaseError(ValueError):
    """Bad input (a case or study that does not parse or validate, a bad argument).

    ``str(e)`` is the message ``edl check`` prints."""

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    field: Optional[str]
    message: str

class RunError(RuntimeError):
    """A run that started and failed, a non-finite result, or an output not written."""

class Case:
    """A validated ParSim or TumSim case."""

    @property
    def kind(self) -> str:
        """ "ParSim" or "TumSim"."""
    @property
    def file(self) -> Optional[pathlib.Path]:
        """The case file, None for a case built from a dict."""
    @property
    def base_dir(self) -> Optional[pathlib.Path]:
        """The folder relative paths in the case are resolved against."""
    def to_dict(self) -> Dict[str, Any]:
        """The case's JSON shape, every field with its defaults."""

class RunResult:
    """What one run produced."""

    trajectory: _Columns
    """{column: array} in trajectory.csv's order (ParSim's ``phase`` as a list of str)."""
    events: _Columns
    """{column: array or list of str} in events.csv's order."""
    summary: Dict[str, Any]
    """summary.json's content, without ``provenance``."""
    report: str
    """The short report ``edl run`` prints."""
    warnings: List[Dict[str, Any]]
    """The run's warnings (code, field, message, ...)."""
    def to_pandas(self) -> Any:
        """The trajectory as a pandas DataFrame (needs pandas)."""
    def events_to_pandas(self) -> Any:
        """The events as a pandas DataFrame (needs pandas)."""
    def write(self, dir: _Path) -> pathlib.Path:
        """Writes what ``edl run`` writes into ``dir``; returns ``dir``."""

class StudyResult:
    """The results of a study (the tables have the columns of the CSV files of ``edl study``)."""

    runs: _Columns
    nominal: Dict[str, Any]
    statistics: Optional[_Columns]
    violations: Optional[_Columns]
    sensitivity: Optional[_Columns]
    landing: _Columns
    landing_spread: Optional[str]
    dispersion: Optional[Dict[str, Any]]
    parameters: List[str]
    metrics: List[str]
    feasible: Optional[List[int]]
    optimum: Optional[int]
    out: Optional[pathlib.Path]
    def to_pandas(self, table: str = "runs") -> Any:
        """"runs", "statistics", "violations", "sensitivity" or "landing" as a DataFrame."""

def load_case(path: _Path) -> Case:
    """Reads and validates a case file; raises CaseError on bad input."""

def case_from_dict(
    d: Dict[str, Any], kind: Optional[str] = None, base_dir: Optional[_Path] = None
) -> Case:
    """A case from its JSON shape; kind "ParSim" or "TumSim" (None: TumSim when ``stop`` is there)."""

def run(case: Case) -> RunResult:
    """Runs a case with the GIL released; raises RunError when the run fails."""

def study(
    source: Union[_Path, Dict[str, Any]],
    threads: Optional[int] = None,
    runs: Optional[Union[range, Tuple[int, int]]] = None,
    progress: bool = True,
    out: Optional[_Path] = None,
    base_dir: Optional[_Path] = None,
) -> StudyResult:
    """Loads and runs a study (file or dict); ``runs`` a shard; ``out`` also writes its files."""

def _us76(altitudes_m: npt.NDArray[np.float64]) -> Dict[str, npt.NDArray[np.float64]]: ...
def _atmosphere(
    model: Union[str, Dict[str, Any]],
    altitudes_m: npt.NDArray[np.float64],
    base_dir: Optional[_Path] = None,
) -> Dict[str, npt.NDArray[np.float64]]: ...
