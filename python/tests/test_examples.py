"""The examples under examples/ run (headless, on short load series) and their
figures and numbers agree with the results they come from."""

import csv
import importlib.util
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image
import numpy as np
import pytest

import kneesim
from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples"
# The ParaView files hold float32: 24-bit significands, a relative error below 6e-8.
FLOAT32_RELATIVE_TOLERANCE = 2 ** -23


def load_example(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def assert_drawn(png):
    image = matplotlib.image.imread(png)
    assert image.shape[0] > 200 and image.shape[1] > 200
    assert image[..., :3].std() > 0.02, f"{png} is blank"


def test_published_sweep(scratch):
    out = scratch / "example-sweep"
    sweep, figure = load_example("published_sweep").main(
        ["--out", str(out), "--samples", "30", "--stiffnesses", "300,1000", "--heights=-2,2", "--workers", "2"])
    assert_drawn(figure)
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["complete"] * 4
    # A lower patella (negative offset) with the same tendon: another PF force.
    assert rows[0]["peak_pf_force_N"] != rows[1]["peak_pf_force_N"]


def test_compare_implants(scratch):
    peaks, figure = load_example("compare_implants").main(["--out", str(scratch / "example-implants"), "--samples", "30"])
    assert_drawn(figure)
    size3, size5 = peaks["kneesim-uc-size3"], peaks["kneesim-uc-size5"]
    assert size3["value"] > 0 and size5["value"] > 0 and size3["value"] != size5["value"]


def test_results_pressure_map(scratch):
    folder, sample, peak_MPa, figure = load_example("results_pressure_map").main(
        ["--out", str(scratch / "example-pressure"), "--samples", "21"])
    assert_drawn(figure)
    run = kneesim.read_results(folder)
    # The insert's largest node pressure in the ParaView file is the larger of the
    # compartments' peak pressures results.csv holds for that sample.
    expected = max(run["medial_peak_pressure_MPa"][sample], run["lateral_peak_pressure_MPa"][sample])
    assert sample == 20
    assert peak_MPa == pytest.approx(expected, rel=FLOAT32_RELATIVE_TOLERANCE)


def test_notebook_example(scratch):
    out = scratch / "example-notebook"
    result = subprocess.run([sys.executable, str(EXAMPLES / "notebook_knee_bend_and_sweep.py"), "--samples", "25",
                             "--out", str(out)], capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    assert result.returncode == 0, result.stderr
    assert_drawn(out / "knee_bend_and_sweep.png")
    assert len(os.listdir(out / "sweep" / "cases")) == 4
