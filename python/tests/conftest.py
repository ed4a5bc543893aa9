"""Shared fixtures of the module's tests: the command line built beside the module,
a short load file (the knee bend's first 40 samples, to keep every run near a second)
and a scratch folder under the build tree."""

import csv
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("KNEESIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHORT_SAMPLES = 40
# results.csv holds 10 significant digits (output/results_table.cc): a value read back
# differs from the double by at most half a unit in the 10th digit, 5e-10 relative.
CSV_RELATIVE_TOLERANCE = 5e-10 * (1 + 1e-6)


def cli_path() -> str:
    path = os.environ.get("KNEESIM_CLI")
    if not path:
        pytest.fail("KNEESIM_CLI is not set (run these tests through ctest)")
    return path


def run_cli(*args, check=True):
    """Runs the kneesim command line; returns the completed process."""
    result = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    if check and result.returncode != 0:
        pytest.fail(f"kneesim {' '.join(map(str, args))} exited {result.returncode}:\n{result.stderr}")
    return result


def read_csv_numbers(path):
    """(header, rows as a float array) of a CSV file, read with Python's csv module:
    independent of the library's reader."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


@pytest.fixture(scope="session")
def scratch(request):
    # One folder per test file (CTest runs one file per case, perhaps in parallel),
    # emptied at the start and left for inspection.
    files = sorted({pathlib.Path(str(item.fspath)).stem for item in request.session.items})
    root = pathlib.Path(os.environ.get("KNEESIM_TEST_TMP", "/tmp/kneesim-python-tests")) / "-".join(files or ["all"])
    if root.exists():
        shutil.rmtree(root)
    root.mkdir(parents=True)
    return root


@pytest.fixture(scope="session")
def short_loads(scratch):
    """The shipped knee bend's comment lines, header and first SHORT_SAMPLES rows."""
    lines = (SOURCE_DIR / "loads" / "knee_bend.csv").read_text().splitlines(keepends=True)
    out, data = [], 0
    header_seen = False
    for line in lines:
        if line.startswith("#") or not line.strip():
            out.append(line)
        elif not header_seen:
            header_seen = True
            out.append(line)
        elif data < SHORT_SAMPLES:
            out.append(line)
            data += 1
    path = scratch / "knee_bend_first40.csv"
    path.write_text("".join(out))
    return path


@pytest.fixture(scope="session")
def cli_run(scratch, short_loads):
    """A CLI run of the short load file (the reference the module is compared with)."""
    out = scratch / "cli-run"
    run_cli("run", "--loads", short_loads, "--out", out, "--quiet")
    return out
