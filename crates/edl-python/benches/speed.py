"""Speed of the bindings (issue 17): the Python overhead of a run over the same run in Rust
on the Stratos III case, and edl.us76 over 10^6 altitudes.

Both sides are timed the same way: wall-clock time around one call (time.perf_counter in
Python around `edl.run(case)`; std::time::Instant in Rust around the same work, by
`edl._edl._rust_run_seconds`), interleaved run by run (Python, Rust, Python, ...) in one
process, the previous result
released before each timing, the minimum over the repetitions taken (the machine is shared:
the minimum is the least disturbed run). The Rust side gives two times: `simulate`
(`edl_parsim::run_in` alone, timed in a loop of its own) and `in_memory` (`MemoryCase::run`: the simulation plus its
trajectory columns, events and summary as Rust data, the same work `edl.run` does before
converting to numpy arrays and dicts). The overhead is edl.run / in_memory - 1.

A benchmark, not a test: `python benches/speed.py` (in the virtual environment after
`maturin develop --release`) prints the figures of benches/README.md ("Python bindings"). It is
not collected by pytest (CI runs `pytest tests`): a wall-clock bar fails on a busy machine
whatever the code does. With EDL_SPEED_BARS=1 it also asserts the issue's bars (overhead
<= 5 %, us76 over 10^6 altitudes <= 50 ms) and exits non-zero when one is missed.
"""

import os
import pathlib
import time

import numpy as np

import edl
from edl import _edl

EXAMPLES = pathlib.Path(__file__).resolve().parents[3] / "examples"
STRICT = os.environ.get("EDL_SPEED_BARS") == "1"


def run_overhead(repeats=300, name="stratos3_alpha0.ron"):
    """(python, simulate, in_memory) minimum seconds of one run of the case."""
    case = edl.load_case(EXAMPLES / name)
    edl.run(case)
    py, simulate, memory = [], [], []
    result = None
    for _ in range(repeats):
        result = None
        start = time.perf_counter()
        result = edl.run(case)
        py.append(time.perf_counter() - start)
        memory.append(_edl._rust_run_seconds(case))
    for _ in range(repeats):
        simulate.append(_edl._rust_run_seconds(case, simulate_only=True))
    assert result.summary["landing"]["speed_m_s"] > 0
    return min(py), min(simulate), min(memory)


def us76_seconds(repeats=30, n=1_000_000):
    """Minimum seconds of edl.us76 over n altitudes from -5 km to 1000 km."""
    z = np.linspace(-5000.0, 1e6, n)
    edl.us76(z[:10])
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        a = edl.us76(z)
        best = min(best, time.perf_counter() - start)
        assert a["density_kg_m3"].shape == (n,)
    return best


if __name__ == "__main__":
    py, simulate, memory = run_overhead(repeats=1000)
    print(f"Stratos III (stratos3_alpha0.ron), min of 1000 interleaved runs:")
    print(f"  edl.run (Python)            {py * 1e3:8.3f} ms")
    print(f"  Rust MemoryCase::run        {memory * 1e3:8.3f} ms")
    print(f"  Rust edl_parsim::run_in     {simulate * 1e3:8.3f} ms")
    print(f"  overhead over MemoryCase::run: {100 * (py / memory - 1):.1f} %")
    seconds = us76_seconds(repeats=50)
    print(f"edl.us76 over 1e6 altitudes (-5 to 1000 km), min of 50: {seconds * 1e3:.1f} ms")
    z = np.linspace(0.0, 86000.0, 1_000_000)
    best = min(
        (lambda s: (edl.us76(z), time.perf_counter() - s)[1])(time.perf_counter()) for _ in range(50)
    )
    print(f"edl.us76 over 1e6 altitudes (0 to 86 km), min of 50: {best * 1e3:.1f} ms")
    if STRICT:
        overhead = py / memory - 1
        assert overhead <= 0.05, f"overhead {100 * overhead:.1f} % > 5 %"
        assert seconds <= 0.050, f"us76 {seconds * 1e3:.1f} ms > 50 ms"
        print("bars met: overhead <= 5 %, us76 <= 50 ms")
