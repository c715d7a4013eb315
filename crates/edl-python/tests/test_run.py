"""edl.run against `edl run`: summaries, trajectories and events equal to the bit."""

import csv
import json
import math

import numpy as np
import pytest

import edl
from conftest import EXAMPLES

CASES = ["stratos3_alpha0.ron", "stratos3_wind.ron", "stratos3_tumsim.ron", "drama_sphere.ron"]


def leaves(value, path="$"):
    """(path, leaf) for every leaf of a JSON value."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from leaves(v, f"{path}.{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from leaves(v, f"{path}[{i}]")
    else:
        yield path, value


def assert_same_bits(ours, theirs):
    """Same structure and every number the same double (float.hex), ints as ints."""
    a, b = list(leaves(ours)), list(leaves(theirs))
    assert [p for p, _ in a] == [p for p, _ in b]
    for (path, x), (_, y) in zip(a, b):
        assert type(x) is type(y), path
        if isinstance(x, float):
            assert x.hex() == y.hex(), f"{path}: {x!r} != {y!r}"
        else:
            assert x == y, path


@pytest.mark.parametrize("name", CASES)
def test_run_is_the_cli_run(name, cli, tmp_path):
    path = EXAMPLES / name
    out = tmp_path / "cli"
    cli("run", path, "--out", out)
    result = edl.run(edl.load_case(path))

    summary = json.loads((out / "summary.json").read_text())
    del summary["provenance"]
    assert_same_bits(result.summary, summary)

    with open(out / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    assert list(result.trajectory) == header
    for k, name_k in enumerate(header):
        column = result.trajectory[name_k]
        cells = [r[k] for r in rows]
        if isinstance(column, list):
            assert column == cells, name_k
        else:
            assert column.dtype == np.float64 and column.shape == (len(rows),)
            expected = np.array([float(c) for c in cells])
            assert np.array_equal(column.view(np.uint64), expected.view(np.uint64)), name_k

    with open(out / "events.csv", newline="") as f:
        events = list(csv.reader(f))
    assert list(result.events) == events[0]
    for k, name_k in enumerate(events[0]):
        cells = [r[k] for r in events[1:]]
        column = result.events[name_k]
        if isinstance(column, list):
            assert column == cells
        else:
            assert [float(c).hex() for c in cells] == [float(x).hex() for x in column]
    assert result.report.splitlines()[0] in cli("run", path, "--out", tmp_path / "again").stdout
    assert result.warnings == summary["warnings"]


def test_write_writes_what_edl_run_writes(cli, tmp_path):
    path = EXAMPLES / "stratos3_wind.ron"
    cli("run", path, "--out", tmp_path / "cli")
    result = edl.run(edl.load_case(path))
    assert result.write(tmp_path / "py") == tmp_path / "py"
    cli_files = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == cli_files
    assert "ground_track.svg" in cli_files
    for name in ["summary.json", "trajectory.csv", "events.csv", "altitude.svg"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_case_from_its_dict_is_the_same_case(tmp_path):
    case = edl.load_case(EXAMPLES / "stratos3_alpha0.ron")
    d = case.to_dict()
    assert d["body"]["mass_kg"] == 16.0 and case.kind == "ParSim"
    again = edl.case_from_dict(d, base_dir=EXAMPLES)
    assert again.to_dict() == d and again.file is None
    assert_same_bits(edl.run(again).summary, edl.run(case).summary)
    # Written from a dict: the same results, with the hash of the case's RON rendering.
    edl.run(again).write(tmp_path / "from_dict")
    written = json.loads((tmp_path / "from_dict" / "summary.json").read_text())
    assert len(written.pop("provenance")["input_hash"]) == 16
    assert_same_bits(written, edl.run(case).summary)
    assert not list(EXAMPLES.glob(".edl-case-*"))


def test_a_heavier_payload_lands_faster_by_the_square_root_of_its_mass():
    """Terminal descent under the main canopy: m g = ½ ρ v² C_D S, so v ∝ √m at the same
    density (the ground): landing speeds of 16 kg and 32 kg differ by √2 to 0.5 %."""
    d = edl.load_case(EXAMPLES / "stratos3_alpha0.ron").to_dict()
    v16 = edl.run(edl.case_from_dict(d)).summary["landing"]["speed_m_s"]
    d["body"]["mass_kg"] = 32.0
    v32 = edl.run(edl.case_from_dict(d)).summary["landing"]["speed_m_s"]
    assert v32 / v16 == pytest.approx(math.sqrt(2.0), rel=5e-3)


def test_tumsim_kind_from_the_stop_field():
    case = edl.load_case(EXAMPLES / "stratos3_tumsim.ron")
    assert case.kind == "TumSim"
    d = case.to_dict()
    assert "stop" in d
    assert edl.case_from_dict(d, base_dir=EXAMPLES).kind == "TumSim"
    assert edl.case_from_dict(d, kind="TumSim", base_dir=EXAMPLES).kind == "TumSim"


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    result = edl.run(edl.load_case(EXAMPLES / "stratos3_alpha0.ron"))
    frame = result.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(result.trajectory)
    assert len(frame) == len(result.trajectory["time_s"])
    assert len(result.events_to_pandas()) == len(result.events["event"])


def test_the_gil_is_released_during_a_run():
    """A Python thread keeps running while another thread is inside edl.run: the longest
    pause of a 1 ms sleep loop stays far below the run's duration (with the GIL held for
    the run, the loop would stop for all of it)."""
    import threading
    import time

    d = edl.load_case(EXAMPLES / "stratos3_alpha0.ron").to_dict()
    d["integration"]["max_time_s"] = 2000.0
    d["integration"]["output_step_s"] = 0.002  # 160 000 rows: a run of about 0.1 s or more
    case = edl.case_from_dict(d)
    done = threading.Event()
    took = []

    def work():
        start = time.perf_counter()
        edl.run(case)
        took.append(time.perf_counter() - start)
        done.set()

    gaps = []
    thread = threading.Thread(target=work)
    thread.start()
    last = time.perf_counter()
    while not done.is_set():
        time.sleep(0.001)
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
    thread.join()
    assert took[0] > 0.05, took
    assert len(gaps) > 10 and max(gaps) < took[0] / 2, (max(gaps), took[0], len(gaps))
