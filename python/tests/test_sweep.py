"""kneesim.sweep: the command line's sweep engine, the same summary, resumable."""

import csv

import kneesim
from conftest import run_cli

GRID = {"patellar_tendon.stiffness_N_per_mm": [300, 1000], "patella.height_offset_mm": "-2:4:2"}


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def without_times(rows):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]


def test_a_four_case_sweep_equals_the_command_lines(scratch, short_loads):
    loads = kneesim.load_series(short_loads)
    py = kneesim.sweep(scratch / "py-sweep", grid=GRID, loads=loads, workers=2)
    assert len(py) == 4 and py.complete, [c["error"] for c in py.cases]
    run_cli("sweep", "--loads", short_loads, "--grid", "patellar_tendon.stiffness_N_per_mm=300,1000",
            "--grid", "patella.height_offset_mm=-2:4:2", "--out", scratch / "cli-sweep", "--workers", "2", "--quiet")
    cli_rows = read_rows(scratch / "cli-sweep" / "summary.csv")
    # The same cases (keys are hashes of configuration and inputs) and the same peaks.
    assert without_times(py.rows) == without_times(cli_rows)
    assert [c["key"] for c in py.cases] == [r["key"] for r in cli_rows]
    # Each case's folder is a results folder.
    run = kneesim.read_results(py.case_folder(3))
    assert run.complete and run.summary["parameters"]["patella.height_offset_mm"] == "2"
    assert py.to_pandas().shape[0] == 4

    # Resumable: run again, every case is found finished and reused as it was.
    again = kneesim.sweep(scratch / "py-sweep", grid=GRID, loads=loads, workers=2)
    assert again.rows == py.rows


def test_cases_as_dicts_and_bad_keys(scratch, short_loads):
    loads = kneesim.load_series(short_loads).head(4)
    import numpy as np
    s = kneesim.sweep(scratch / "dict-sweep", cases=[{"patella.height_offset_mm": np.float64(1.5)}], loads=loads,
                      workers=1)
    assert s.complete and s.cases[0]["assignments"] == {"patella.height_offset_mm": "1.5"}
    try:
        kneesim.sweep(scratch / "bad-sweep", grid={"no.such_key_mm": [1]}, loads=loads)
    except kneesim.InputError as e:
        assert "no.such_key_mm" in str(e)
    else:
        raise AssertionError("an unknown key was swept")


STUDY = """name = "py"
[base]
loads = "{loads}"
[cohort]
table = "{cohort}"
[[configurations]]
name = "base"
reference = true
[[configurations]]
name = "raised"
[configurations.overrides]
"patella.height_offset_mm" = 1
[statistics]
quantities = ["patella_shift_mm"]
flexion_step_deg = 10
"""


def test_a_study_gives_the_command_lines_statistics(scratch, short_loads):
    cohort = scratch / "cohort.csv"
    cohort.write_text("specimen,patellar_tendon.stiffness_N_per_mm\nA,400\nB,650\n")
    file = scratch / "study.toml"
    file.write_text(STUDY.format(loads=short_loads, cohort=cohort))
    py = kneesim.study(file, scratch / "py-study", workers=2)
    assert py.statistics_written and [c["status"] for c in py.cases] == ["complete"] * 4
    assert [(c["specimen"], c["configuration"]) for c in py.cases] == [
        ("A", "base"), ("A", "raised"), ("B", "base"), ("B", "raised")]
    run_cli("study", file, "--out", scratch / "cli-study", "--workers", "2", "--no-plot", "--quiet")
    statistics = sorted(p.relative_to(scratch / "cli-study") for p in (scratch / "cli-study" / "statistics").rglob("*.csv"))
    assert statistics
    for relative in statistics:
        assert (scratch / "py-study" / relative).read_bytes() == (scratch / "cli-study" / relative).read_bytes(), relative
    assert py.statistics("patella_shift_mm/mean_curves").shape[0] > 0
