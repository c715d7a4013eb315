"""Stratos III from Python: one ParSim run and a small Monte Carlo study, plotted with
matplotlib when it is installed.

    pip install ./crates/edl-python matplotlib      # from the repository's root
    python crates/edl-python/examples/stratos3.py [OUT_DIR]

The run is examples/stratos3_wind.ron (3-D ParSim with a westerly wind: the landing point
comes through); the study disperses its mass (±10 %, uniform) and its main canopy's
deployment altitude (σ = 30 m) over 200 runs. Without matplotlib the figures are skipped and
the numbers are printed. OUT_DIR (default: out/python) receives what `edl run` writes and the
figures.
"""

import pathlib
import sys

import numpy as np

import edl

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


def main(out: pathlib.Path) -> None:
    case = edl.load_case(EXAMPLES / "stratos3_wind.ron")
    result = edl.run(case)
    t = result.trajectory
    landing = result.summary["landing"]
    print(result.report)
    print(
        f"landing at {landing['latitude_deg']:.5f}°, {landing['longitude_deg']:.5f}° "
        f"({landing['east_m']:.0f} m east, {landing['north_m']:.0f} m north), "
        f"{landing['speed_m_s']:.2f} m/s"
    )
    result.write(out / "run")
    print(f"wrote what `edl run` writes to {out / 'run'}")

    study = edl.study(
        {
            "name": "Stratos III with wind, mass and main deployment dispersed",
            "base": {"File": "stratos3_wind.ron"},
            "method": {
                "MonteCarlo": {
                    "runs": 200,
                    "seed": 2018,
                    "dispersions": [
                        {"parameter": "body.mass_kg", "mode": "Relative",
                         "distribution": {"Uniform": {"low": -0.1, "high": 0.1}}},
                        {"parameter": "stages[name=main].trigger.altitude_m", "mode": "Offset",
                         "distribution": {"Normal": {"mean": 0.0, "std": 30.0}}},
                    ],
                }
            },
            "constraints": ["Envelopes"],
        },
        base_dir=EXAMPLES,
    )
    speed = study.runs["landing.speed_m_s"]
    print(f"{len(speed)} runs: landing speed {np.mean(speed):.2f} ± {np.std(speed, ddof=1):.2f} m/s")
    if study.landing_spread:
        print(study.landing_spread)
    top = study.sensitivity
    for metric, inp, src in zip(top["metric"], top["input"], top["src"]):
        if metric == "landing.speed_m_s":
            print(f"  SRC of {inp} on the landing speed: {src:+.3f}")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figures")
        return
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.5))
    a1.plot(t["time_s"], t["altitude_m"] / 1e3)
    a1.set(xlabel="time [s]", ylabel="altitude [km]", title="Altitude")
    a2.plot(t["time_s"], t["speed_m_s"])
    a2.set(xlabel="time [s]", ylabel="speed [m/s]", title="Speed", yscale="log")
    a3.scatter(study.landing["east_m"] / 1e3, study.landing["north_m"] / 1e3, s=6,
               c=study.runs["body.mass_kg"])
    a3.set(xlabel="east [km]", ylabel="north [km]", title="Landing points (colour: mass)")
    a3.set_aspect("equal", adjustable="datalim")
    fig.tight_layout()
    path = out / "stratos3.png"
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "python")
