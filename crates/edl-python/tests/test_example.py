"""examples/stratos3.py runs: a case, a 200-run study, outputs written (figures only with
matplotlib)."""

import importlib.util
import json
import pathlib


def test_the_example_runs(tmp_path, capsys):
    path = pathlib.Path(__file__).resolve().parents[1] / "examples" / "stratos3.py"
    spec = importlib.util.spec_from_file_location("stratos3_example", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main(tmp_path)
    out = capsys.readouterr().out
    assert "200 runs: landing speed" in out and "Landing points (200 runs)" in out
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["landing"]["speed_m_s"] > 0 and "provenance" in summary
