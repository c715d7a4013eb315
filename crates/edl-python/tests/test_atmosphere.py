"""edl.us76 and edl.atmosphere against `edl atmosphere`, the standard's published values and
closed forms."""

import csv
import io
import math
import os
import pathlib

import numpy as np
import pytest

import edl
from conftest import EXAMPLES

COLUMNS = ["altitude_m", "temperature_K", "pressure_Pa", "density_kg_m3",
           "speed_of_sound_m_s", "dynamic_viscosity_Pa_s", "molar_mass_kg_mol"]


def test_us76_is_the_crates_us76(cli):
    """Every value of `edl atmosphere` from -5 to 1000 km (printed with 6 decimals for T
    and a, 9 significant digits otherwise) equals edl.us76 at the printed precision."""
    text = cli("atmosphere", "--from-km", "-5", "--to-km", "1000", "--step-km", "0.5").stdout
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == COLUMNS
    rows = rows[1:]
    z = np.array([float(r[0]) for r in rows])
    ours = edl.us76(z)
    assert list(ours) == COLUMNS and len(z) == 2011
    for k, name in enumerate(COLUMNS):
        cells = [r[k] for r in rows]
        if name == "dynamic_viscosity_Pa_s":
            defined = np.array([c != "" for c in cells])
            assert np.array_equal(defined, np.isfinite(ours[name]))
            assert defined.sum() == np.count_nonzero(z <= 86000.0)
            printed = np.array([float(c) for c in cells if c])
            assert np.allclose(ours[name][defined], printed, rtol=5e-9, atol=0)
        elif name in ("temperature_K", "speed_of_sound_m_s"):
            assert np.allclose(ours[name], [float(c) for c in cells], rtol=0, atol=5e-7)
        else:
            assert np.allclose(ours[name], [float(c) for c in cells], rtol=5e-9, atol=0), name


def test_us76_against_the_published_table():
    """The standard's Table I (refdata/us76/published_levels.csv), with the crate's stated
    tolerances: 0.01 K; 1e-4 relative below 86 km, 0.2 % above."""
    folder = os.environ.get("EDL_US76_DIR")
    if not folder:
        if os.environ.get("CI", "") not in ("", "0", "false"):
            pytest.fail("EDL_US76_DIR is not set")
        pytest.skip("EDL_US76_DIR is not set")
    with open(pathlib.Path(folder) / "published_levels.csv", newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, rows = rows[0], rows[1:]
    z = np.array([float(r[0]) * 1e3 for r in rows])
    ours = edl.us76(z)
    checked = 0
    for row, i in zip(rows, range(len(rows))):
        tol = 1e-4 if z[i] <= 86000.0 else 2e-3
        for name, cell in zip(header[1:], row[1:]):
            if not cell:
                continue
            x = ours[name][i]
            if name == "temperature_K":
                assert abs(x - float(cell)) <= 0.01, (z[i], name)
            else:
                assert abs(x / float(cell) - 1) <= tol, (z[i], name, x, cell)
            checked += 1
    assert checked >= 60


def test_sea_level_and_the_tropopause():
    """Values of the standard: sea level 288.15 K, 101 325 Pa, 1.2250 kg/m3, 340.29 m/s,
    1.7894e-5 Pa s; at 11 km geopotential (11 019.1 m geometric) 216.65 K."""
    s = edl.us76(0.0)
    assert s["temperature_K"] == 288.15
    assert s["pressure_Pa"] == pytest.approx(101325.0, rel=1e-15)
    assert s["density_kg_m3"] == pytest.approx(1.2250, abs=5e-5)
    assert s["speed_of_sound_m_s"] == pytest.approx(340.29, abs=5e-3)
    assert s["dynamic_viscosity_Pa_s"] == pytest.approx(1.7894e-5, rel=1e-4)
    r_e = 6356766.0
    tropopause = r_e * 11000.0 / (r_e - 11000.0)
    assert edl.us76(tropopause)["temperature_K"] == pytest.approx(216.65, abs=1e-9)
    # The ideal gas law holds in every row: p = rho R* T / M with R* = 8.31432 J/(mol K)
    # below 86 km; above, the standard computes p = n k T with k N_A = 8.31434 (2.4e-6 more).
    z = np.linspace(-5000.0, 1e6, 10001)
    a = edl.us76(z)
    r_star = 8.31432
    ratio = a["pressure_Pa"] * a["molar_mass_kg_mol"] / (a["density_kg_m3"] * r_star * a["temperature_K"])
    low = z <= 86000.0
    assert np.allclose(ratio[low], 1.0, rtol=1e-9)
    k_na = 1.380622e-23 * 6.022169e23
    assert np.allclose(ratio[~low], k_na / r_star, rtol=1e-9)


def test_shapes():
    z = np.linspace(0.0, 5e4, 12).reshape(3, 4)
    a = edl.us76(z)
    assert a["temperature_K"].shape == (3, 4)
    assert np.array_equal(a["altitude_m"], z)
    assert np.array_equal(edl.us76(z.ravel())["density_kg_m3"], a["density_kg_m3"].ravel())
    assert isinstance(edl.us76(1000)["pressure_Pa"], float)
    assert edl.us76([])["pressure_Pa"].shape == (0,)
    strided = np.linspace(0.0, 1e5, 101)[::10]
    assert np.array_equal(edl.us76(strided)["pressure_Pa"], edl.us76(strided.copy())["pressure_Pa"])


def test_other_atmospheres():
    z = np.linspace(0.0, 30000.0, 31)
    e = edl.atmosphere(
        {"Exponential": {"surface_density_kg_m3": 1.2, "scale_height_m": 7000.0, "temperature_k": 250.0}},
        z,
    )
    assert np.allclose(e["density_kg_m3"], 1.2 * np.exp(-z / 7000.0), rtol=1e-12)
    assert np.all(e["temperature_K"] == 250.0)
    c = edl.atmosphere({"Constant": {"density_kg_m3": 0.5, "speed_of_sound_m_s": 300.0}}, z)
    assert np.all(c["density_kg_m3"] == 0.5) and np.all(c["speed_of_sound_m_s"] == 300.0)
    assert np.array_equal(edl.atmosphere("Us76", z)["pressure_Pa"], edl.us76(z)["pressure_Pa"])
    # The atmosphere of a case, as to_dict() shows it: the wind case's is US76.
    model = edl.load_case(EXAMPLES / "stratos3_wind.ron").to_dict()["atmosphere"]
    assert np.array_equal(edl.atmosphere(model, z)["density_kg_m3"], edl.us76(z)["density_kg_m3"])


def test_a_sounding_blends_into_us76():
    """examples/soundings/el_arenosillo.txt (UWyo TEXT:LIST): a sounding atmosphere equals US76 well above its top plus the
    blending height, and is finite everywhere in between."""
    model = {"Sounding": {"path": "el_arenosillo.txt", "format": "Auto", "blending_height_m": 10000.0}}
    z = np.linspace(5000.0, 120000.0, 116)
    s = edl.atmosphere(model, z, base_dir=EXAMPLES / "soundings")
    assert all(np.all(np.isfinite(s[k])) for k in COLUMNS if k != "dynamic_viscosity_Pa_s")
    high = z >= 110000.0
    assert np.allclose(s["pressure_Pa"][high], edl.us76(z[high])["pressure_Pa"], rtol=1e-12)
