"""read_results: a results folder the command line wrote, complete or not, as arrays."""

import json
import shutil

import numpy as np

import kneesim
from conftest import CSV_RELATIVE_TOLERANCE, read_csv_numbers


def test_read_results_of_a_cli_run_equals_its_csv(cli_run):
    run = kneesim.read_results(cli_run)
    header, rows = read_csv_numbers(cli_run / "results.csv")
    assert run.complete
    assert run.columns == header
    # Both read the same 10-digit text into doubles: equal exactly.
    np.testing.assert_array_equal(run.data, rows)
    summary = json.loads((cli_run / "summary.json").read_text())
    assert run.summary == summary
    np.testing.assert_array_equal(run.to_pandas()["flexion_deg"].to_numpy(), rows[:, header.index("flexion_deg")])


def test_read_results_of_an_incomplete_run(cli_run, scratch):
    # A run killed after 25 samples: its rows so far, a summary marked incomplete.
    folder = scratch / "killed-run"
    shutil.copytree(cli_run, folder)
    lines = (folder / "results.csv").read_text().splitlines(keepends=True)
    (folder / "results.csv").write_text("".join(lines[:26]))
    summary = json.loads((folder / "summary.json").read_text())
    summary["complete"] = False
    summary["error"] = "killed"
    (folder / "summary.json").write_text(json.dumps(summary))
    run = kneesim.read_results(folder)
    assert not run.complete
    assert run.error == "killed"
    assert run.samples == 25
    full = kneesim.read_results(cli_run)
    np.testing.assert_array_equal(run.data, full.data[:25])
    # Killed before summary.json was written: still readable.
    (folder / "summary.json").unlink()
    run = kneesim.read_results(folder)
    assert not run.complete and run.summary == {} and run.samples == 25


def test_a_bad_results_csv_names_file_and_line(cli_run, scratch):
    folder = scratch / "bad-results"
    shutil.copytree(cli_run, folder)
    lines = (folder / "results.csv").read_text().splitlines(keepends=True)
    cells = lines[3].split(",")
    cells[2] = "oops"
    lines[3] = ",".join(cells)
    (folder / "results.csv").write_text("".join(lines))
    try:
        kneesim.read_results(folder)
    except kneesim.InputError as e:
        assert e.file.endswith("results.csv")
        assert e.line == 4
        assert e.value == "oops"
    else:
        raise AssertionError("a non-number cell was accepted")
