"""Bad input raises edl.CaseError with file:line:col and the field; failed runs edl.RunError;
nothing crashes the interpreter."""

import math
import re

import numpy as np
import pytest

import edl
from conftest import EXAMPLES

STRATOS = EXAMPLES / "stratos3_alpha0.ron"


def line_col(text, needle):
    at = text.index(needle)
    line = text.count("\n", 0, at) + 1
    return line, at - (text.rfind("\n", 0, at) + 1) + 1


def same_message(ours, cli_stderr):
    """Whether `edl check`'s report (miette: `×`, `│`, wrapped lines) says `ours`."""
    flat = "".join(cli_stderr.replace("×", " ").replace("│", " ").split())
    return "".join(ours.split()) in flat


def bad_copy(tmp_path, old, new, name="bad.ron", source=STRATOS):
    text = source.read_text()
    assert old in text
    bad = tmp_path / name
    bad.write_text(text.replace(old, new, 1))
    return bad, text.replace(old, new, 1)


def test_an_out_of_range_value_is_located(tmp_path, cli):
    bad, text = bad_copy(tmp_path, "mass_kg: 16.0", "mass_kg: -16.0")
    with pytest.raises(edl.CaseError) as info:
        edl.load_case(bad)
    e = info.value
    assert (e.line, e.column) == line_col(text, "mass_kg: -16.0")
    assert e.file == str(bad) and e.field == "body.mass_kg"
    assert str(e) == f"{bad}:{e.line}:{e.column}: {e.message}"
    assert "-16" in e.message and "[0.001, 1e6]" in e.message
    assert isinstance(e, ValueError)
    # The same message as `edl check`, exit code 2.
    check = cli("check", bad, check=False)
    assert check.returncode == 2 and same_message(str(e), check.stderr)


def test_a_syntax_error_is_located(tmp_path, cli):
    bad, text = bad_copy(tmp_path, "mass_kg: 16.0,", "mass_kg: 16.0,,")
    with pytest.raises(edl.CaseError) as info:
        edl.load_case(bad)
    e = info.value
    line, _ = line_col(text, "mass_kg: 16.0,,")
    assert e.line == line and e.column is not None and e.file == str(bad)
    assert re.match(rf"{re.escape(str(bad))}:{line}:\d+: ", str(e))
    assert same_message(str(e), cli("check", bad, check=False).stderr)


def test_an_unknown_field_names_the_field(tmp_path):
    bad, text = bad_copy(tmp_path, "mass_kg: 16.0,", "mass_kg: 16.0, mass_lb: 3.0,")
    with pytest.raises(edl.CaseError) as info:
        edl.load_case(bad)
    e = info.value
    assert (e.line, e.column) == line_col(text, "mass_lb")
    assert "mass_lb" in e.message


def test_a_missing_file_and_a_study_file_as_a_case(tmp_path):
    with pytest.raises(edl.CaseError) as info:
        edl.load_case(tmp_path / "nowhere.ron")
    assert info.value.file == str(tmp_path / "nowhere.ron") and info.value.line is None
    with pytest.raises(edl.CaseError) as info:
        edl.load_case(EXAMPLES / "stratos3_grid.ron")
    assert info.value.line is not None and "edl study" in str(info.value)


def test_bad_dicts():
    d = edl.load_case(STRATOS).to_dict()
    d["body"]["mass_kg"] = 0.0
    with pytest.raises(edl.CaseError) as info:
        edl.case_from_dict(d)
    e = info.value
    assert e.file == "<dict>" and e.line is None and e.field == "body.mass_kg"
    assert str(e) == f"<dict>: {e.message}"
    d["body"]["mass_kg"] = math.nan
    with pytest.raises(edl.CaseError, match=r"\$\.body\.mass_kg: NaN is not a finite number"):
        edl.case_from_dict(d)
    d["body"]["mass_kg"] = "heavy"
    with pytest.raises(edl.CaseError, match="not a ParSim case"):
        edl.case_from_dict(d)
    d["body"]["mass_kg"] = {1, 2}
    with pytest.raises(edl.CaseError, match=r"\$\.body\.mass_kg: cannot hold a set"):
        edl.case_from_dict(d)
    d["body"]["mass_kg"] = np.float64(16.0)
    assert edl.case_from_dict(d).to_dict()["body"]["mass_kg"] == 16.0
    del d["initial"]
    with pytest.raises(edl.CaseError) as info:
        edl.case_from_dict(d)
    assert info.value.field == "initial"
    for junk in [123, "text", [1, 2], None, {"body": object()}, {1: 2}]:
        with pytest.raises(edl.CaseError):
            edl.case_from_dict(junk)
    with pytest.raises(edl.CaseError, match="kind"):
        edl.case_from_dict({}, kind="Rocket")
    deep = {}
    node = deep
    for _ in range(1000):
        node["a"] = {}
        node = node["a"]
    with pytest.raises(edl.CaseError, match="nested deeper"):
        edl.case_from_dict(deep)


def test_a_failed_run_raises_run_error():
    d = edl.load_case(STRATOS).to_dict()
    d["integration"]["max_time_s"] = 10.0
    case = edl.case_from_dict(d)
    with pytest.raises(edl.RunError, match="no landing before the time limit of 10 s"):
        edl.run(case)
    assert isinstance(edl.RunError("x"), RuntimeError)


def test_bad_studies(tmp_path):
    bad, text = bad_copy(
        tmp_path,
        '"landing.speed_m_s",',
        '"landing.sped_m_s",',
        name="study.ron",
        source=EXAMPLES / "stratos3_grid.ron",
    )
    (tmp_path / "stratos3_alpha0.ron").write_text(STRATOS.read_text())
    with pytest.raises(edl.CaseError) as info:
        edl.study(bad, progress=False)
    e = info.value
    assert e.file == str(bad) and e.field.startswith("key_metrics[")
    assert (e.line, e.column) == line_col(text, '"landing.sped_m_s"')
    assert "landing.speed_m_s" in e.message  # the nearest metric is suggested
    with pytest.raises(edl.CaseError, match="runs"):
        edl.study(EXAMPLES / "stratos3_grid.ron", runs=(5, 5), progress=False)
    with pytest.raises(edl.CaseError, match="runs"):
        edl.study(EXAMPLES / "stratos3_grid.ron", runs=(0, 241), progress=False)
    with pytest.raises(edl.CaseError, match="threads"):
        edl.study(EXAMPLES / "stratos3_grid.ron", threads=0, progress=False)
    with pytest.raises(edl.CaseError, match="not a study"):
        edl.study({"base": {"File": "x.ron"}}, progress=False)
    with pytest.raises(edl.CaseError, match="source"):
        edl.study(42, progress=False)
    # A dict has no lines: its errors name `<dict>` and the field.
    grid = {"base": {"File": "nope.ron"}, "method": {"Grid": {"axes": [
        {"parameter": "body.mass_kg", "values": {"List": [10.0]}}]}}}
    with pytest.raises(edl.CaseError) as info:
        edl.study(grid, base_dir=EXAMPLES, progress=False)
    e = info.value
    assert (e.file, e.line, e.column, e.field) == ("<dict>", None, None, "base")
    assert str(e).startswith("<dict>: `base`: the base case ") and "nope.ron does not exist" in str(e)


def test_bad_atmospheres():
    with pytest.raises(ValueError, match=r"altitude_m\[2\] = NaN"):
        edl.us76([0.0, 1.0, math.nan])
    with pytest.raises(ValueError, match=r"altitude_m\[1\] = 2e6"):
        edl.us76([0.0, 2e6])
    with pytest.raises(ValueError):
        edl.us76(["high"])
    with pytest.raises(edl.CaseError, match="not an atmosphere model"):
        edl.atmosphere("Mars", [0.0])
    with pytest.raises(edl.CaseError, match="model"):
        edl.atmosphere({"Constant": {"density_kg_m3": -1.0, "speed_of_sound_m_s": 300.0}}, [0.0])
    with pytest.raises(edl.CaseError, match="model"):
        edl.atmosphere({"Table": {"path": "no/such/file.csv"}}, [0.0])
