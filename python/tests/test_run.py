"""Model.run: the arrays it returns are the rows results.csv holds, the run is the
command line's run, and the solve releases the GIL."""

import threading
import time

import numpy as np
import pytest

import kneesim
from conftest import CSV_RELATIVE_TOLERANCE, SHORT_SAMPLES, read_csv_numbers


@pytest.fixture(scope="module")
def python_run(scratch, short_loads):
    return kneesim.Model().run(kneesim.load_series(short_loads), out=scratch / "py-run", progress=False)


def test_arrays_equal_the_results_csv_the_run_wrote(python_run):
    header, rows = read_csv_numbers(f"{python_run.path}/results.csv")
    assert python_run.complete, python_run.error
    assert python_run.columns == header
    assert python_run.data.shape == (SHORT_SAMPLES, len(header))
    # In memory the doubles, on disk their 10-digit text.
    np.testing.assert_allclose(python_run.data, rows, rtol=CSV_RELATIVE_TOLERANCE, atol=0)
    df = python_run.to_pandas()
    assert list(df.columns) == header
    np.testing.assert_array_equal(df["pf_force_N"].to_numpy(), python_run["pf_force_N"])


def test_summary_is_the_runs_summary_json(python_run):
    s = python_run.summary
    assert s["complete"] is True
    # The peak patello-femoral force is the largest pf_force_N of the rows.
    peak = s["results"]["peaks"]["pf_force_N"]
    assert s["results"]["samples_solved"] == python_run.samples
    assert python_run["pf_force_N"][peak["sample"]] == pytest.approx(peak["value"], rel=CSV_RELATIVE_TOLERANCE)
    assert peak["value"] == pytest.approx(python_run["pf_force_N"].max(), rel=CSV_RELATIVE_TOLERANCE)


def test_same_inputs_give_the_command_lines_run(python_run, cli_run):
    # The same inputs resolved the same way (workflow/run_inputs.h): the same run key
    # and byte-identical results.
    py_marker = (python_run.path + "/.kneesim-run")
    import json
    with open(py_marker) as f, open(cli_run / ".kneesim-run") as g:
        assert json.load(f)["run_key"] == json.load(g)["run_key"]
    with open(f"{python_run.path}/results.csv", "rb") as f:
        assert f.read() == (cli_run / "results.csv").read_bytes()


def test_parameters_change_the_run(scratch, short_loads):
    loads = kneesim.load_series(short_loads).head(8)
    soft = kneesim.Model(parameters={"patellar_tendon.stiffness_N_per_mm": 300}).run(loads, progress=False)
    stiff = kneesim.Model(parameters={"patellar_tendon.stiffness_N_per_mm": 1000}).run(loads, progress=False)
    assert soft.summary["parameters"]["patellar_tendon.stiffness_N_per_mm"] == "300"
    assert not np.array_equal(soft["p_FP_z_mm"], stiff["p_FP_z_mm"])


def test_the_solve_releases_the_gil(short_loads):
    loads = kneesim.load_series(short_loads).head(12)
    model = kneesim.Model()
    done = threading.Event()
    ticks = 0

    def solve():
        model.run(loads, progress=False)
        done.set()

    thread = threading.Thread(target=solve)
    start = time.monotonic()
    thread.start()
    # While the solver thread holds no GIL this thread keeps running Python.
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    thread.join()
    elapsed = time.monotonic() - start
    assert elapsed > 0.1, "the run was too short to tell"
    # At least a tick per 10 ms of the run (sleep(0.001) allows about one per ms).
    assert ticks > elapsed / 0.010, (ticks, elapsed)
