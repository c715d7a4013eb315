"""edl.study: bit-identical for 1 and 2 threads, equal to the files `edl study` writes,
studies from dicts, shards, landing points, and Ctrl-C."""

import csv
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import edl
from conftest import EXAMPLES

GRID = EXAMPLES / "stratos3_grid.ron"


def same_column(a, b):
    if isinstance(a, list):
        return a == b
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(
        a.view(np.uint64 if a.dtype == np.float64 else a.dtype),
        b.view(np.uint64 if b.dtype == np.float64 else b.dtype),
    )


def assert_same_runs(x, y):
    assert list(x.runs) == list(y.runs)
    for name in x.runs:
        assert same_column(x.runs[name], y.runs[name]), name


def wind_mc(runs, seed=7):
    """A small Monte Carlo of the 3-D ParSim case with wind (landing points), as a dict."""
    return {
        "name": "wind Monte Carlo",
        "base": {"File": "stratos3_wind.ron"},
        "method": {
            "MonteCarlo": {
                "runs": runs,
                "seed": seed,
                "dispersions": [
                    {
                        "parameter": "body.mass_kg",
                        "mode": "Relative",
                        "distribution": {"Uniform": {"low": -0.1, "high": 0.1}},
                    },
                    {
                        "parameter": "stages[name=main].trigger.altitude_m",
                        "mode": "Offset",
                        "distribution": {"Normal": {"mean": 0.0, "std": 30.0}},
                    },
                ],
            }
        },
        "constraints": ["Envelopes"],
    }


def test_one_and_two_threads_agree_to_the_bit():
    one = edl.study(GRID, threads=1, progress=False)
    two = edl.study(GRID, threads=2, progress=False)
    assert len(one.runs["index"]) == 240 and one.runs["index"].dtype == np.int64
    assert_same_runs(one, two)
    for table in ["statistics", "sensitivity", "violations"]:
        a, b = getattr(one, table), getattr(two, table)
        assert list(a) == list(b)
        assert all(same_column(a[k], b[k]) for k in a), table
    assert one.optimum == two.optimum and one.feasible == two.feasible
    mc1 = edl.study(wind_mc(40), threads=1, progress=False, base_dir=EXAMPLES)
    mc2 = edl.study(wind_mc(40), threads=2, progress=False, base_dir=EXAMPLES)
    assert_same_runs(mc1, mc2)


def read_csv(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], rows[1:]


def test_the_tables_are_the_files_of_edl_study(tmp_path, cli):
    cli("study", GRID, "--out", tmp_path / "cli", "--threads", "2")
    result = edl.study(GRID, progress=False, out=tmp_path / "py")
    assert result.out == tmp_path / "py"
    for name in ["runs.csv", "statistics.csv", "sensitivity.csv", "violations.csv"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    memory = edl.study(GRID, progress=False)
    assert memory.out is None
    header, rows = read_csv(tmp_path / "cli" / "runs.csv")
    assert header == list(memory.runs)
    for k, name in enumerate(header):
        column = memory.runs[name]
        cells = [r[k] for r in rows]
        if isinstance(column, list):
            assert column == cells, name
        elif column.dtype == np.int64:
            assert column.tolist() == [int(c) for c in cells], name
        else:
            expected = np.array([float(c) if c else np.nan for c in cells])
            assert np.array_equal(column, expected, equal_nan=True), name
    for table, file in [("statistics", "statistics.csv"), ("sensitivity", "sensitivity.csv"),
                        ("violations", "violations.csv")]:
        header, rows = read_csv(tmp_path / "cli" / file)
        ours = getattr(memory, table)
        assert list(ours) == header
        for k, name in enumerate(header):
            cells = [r[k] for r in rows]
            column = ours[name]
            if isinstance(column, list):
                assert column == cells, (table, name)
            else:
                assert [float(c) for c in cells] == [float(x) for x in column], (table, name)
    # The grid's optimum is the one `edl study` prints.
    printed = cli("study", GRID, "--out", tmp_path / "cli2").stdout
    assert f"optimum: run {memory.optimum}:" in printed


def test_a_shard_is_a_slice_of_the_study():
    full = edl.study(GRID, progress=False)
    shard = edl.study(GRID, runs=(24, 48), progress=False)
    same = edl.study(GRID, runs=range(24, 48), progress=False)
    assert shard.statistics is None and shard.sensitivity is None and shard.feasible is None
    for name in full.runs:
        assert same_column(shard.runs[name], same.runs[name])
        if isinstance(full.runs[name], list):
            assert shard.runs[name] == full.runs[name][24:48]
        else:
            assert same_column(shard.runs[name], full.runs[name][24:48]), name
    assert shard.nominal == full.nominal


def test_a_study_from_a_dict_is_the_study_of_its_file(tmp_path):
    text = GRID.read_text()
    grid = {
        "base": {"File": "stratos3_alpha0.ron"},
        "method": {
            "Grid": {
                "axes": [
                    {"parameter": "stages[name=drogue].area_m2",
                     "values": {"Linspace": {"start": 0.1, "end": 0.4, "count": 4}}},
                    {"parameter": "stages[name=main].area_m2",
                     "values": {"List": [1.5, 2.0, 2.5, 3.0, 3.5]}},
                    {"parameter": "stages[name=drogue].trigger.altitude_m",
                     "values": {"List": [3000.0, 4000.0, 5000.0]}},
                    {"parameter": "stages[name=main].trigger.altitude_m",
                     "values": {"List": [600.0, 800.0, 1000.0, 1200.0]}},
                ]
            }
        },
    }
    assert "Linspace(start: 0.1, end: 0.4, count: 4)" in text
    from_dict = edl.study(grid, base_dir=EXAMPLES, progress=False)
    from_file = edl.study(GRID, progress=False)
    assert_same_runs(from_dict, from_file)
    assert from_dict.optimum is None  # the dict has no objective


def test_landing_points_come_through():
    """3-D ParSim with wind: every run reports its landing point; the dispersion of the
    landing east of the launch site is that of the runs, and the spread line is there."""
    result = edl.study(wind_mc(40), base_dir=EXAMPLES, progress=False)
    landing = result.landing
    for name in ["latitude_deg", "longitude_deg", "north_m", "east_m", "drift_m", "speed_m_s"]:
        assert np.all(np.isfinite(landing[name])), name
        assert same_column(landing[name], result.runs["landing." + name])
    k = result.statistics["metric"].index("landing.east_m")
    assert result.statistics["mean"][k] == pytest.approx(np.mean(landing["east_m"]), rel=1e-12)
    assert result.statistics["std"][k] == pytest.approx(np.std(landing["east_m"], ddof=1), rel=1e-9)
    assert result.landing_spread.startswith("Landing points (40 runs): north ")
    drift = np.hypot(landing["north_m"], landing["east_m"])
    assert np.allclose(drift, landing["drift_m"], rtol=1e-9)


def test_dispersion_is_that_of_dispersion_json(tmp_path):
    """The landing dispersion of a study with a recovery zone and a keep-out zone: the same
    dict from a study run in memory, from one writing its files, and in dispersion.json."""
    path = EXAMPLES / "stratos3_dispersion.ron"
    in_memory = edl.study(path, progress=False)
    written = edl.study(path, progress=False, out=tmp_path / "disp")
    with open(tmp_path / "disp" / "dispersion.json") as f:
        from_file = json.load(f)
    assert in_memory.dispersion == from_file
    assert written.dispersion == from_file
    assert from_file["landing_points"] == 2000
    assert [z["kind"] for z in from_file["zones"]] == ["recovery", "keep_out"]
    # the zone probability is the share of the listed runs
    recovery = from_file["zones"][0]
    assert recovery["count"] == len(recovery["run_indices"])
    assert recovery["probability"] == pytest.approx(recovery["count"] / 2000, rel=1e-15)


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    result = edl.study(GRID, progress=False)
    assert len(result.to_pandas()) == 240
    assert list(result.to_pandas("statistics").columns)[:3] == ["metric", "n", "mean"]


def test_progress_goes_to_stderr(capsys):
    edl.study(GRID, runs=(0, 10), progress=True)
    err = capsys.readouterr().err
    assert err.endswith("\n") and "study: 10/10 runs" in err


def test_ctrl_c_interrupts_a_study(tmp_path):
    """SIGINT 0.5 s into a study of 10 000 runs on one thread (several seconds): the call
    raises KeyboardInterrupt within a second of the signal and writes nothing."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    study = EXAMPLES / "stratos3_montecarlo.ron"
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        edl.study(study, threads=1, progress=False, out=tmp_path / "out")
    took = time.perf_counter() - start
    timer.join()
    assert 0.5 <= took < 1.5, took
    assert not (tmp_path / "out").exists()
    assert not [p for p in tmp_path.iterdir()]  # no staging directory left behind
    # The study runs normally afterwards.
    assert len(edl.study(GRID, runs=(0, 4), progress=False).runs["index"]) == 4
