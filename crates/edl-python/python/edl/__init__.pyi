"""Type stubs of the edl package."""

import os
from typing import Any, Dict, Optional, Union

from ._edl import (
    Case as Case,
    CaseError as CaseError,
    RunError as RunError,
    RunResult as RunResult,
    StudyResult as StudyResult,
    __version__ as __version__,
    case_from_dict as case_from_dict,
    load_case as load_case,
    run as run,
    study as study,
)

def us76(altitudes_m: Any) -> Dict[str, Any]: ...
def atmosphere(
    model: Union[str, Dict[str, Any]],
    altitudes_m: Any,
    base_dir: Optional[Union[str, os.PathLike]] = None,
) -> Dict[str, Any]: ...
