"""OpenSim's own readers (opensim.Storage and opensim.TimeSeriesTable, OpenSim 4.6
from PyPI) on kneesim's exports (`kneesim export`: kinematics.mot, forces.sto;
docs/opensim-export.md): column names, units (inDegrees), row count and values
against results.csv. Skipped where `opensim` does not import (.ci/run installs it
into BUILD/opensim-venv; docs/python.md). Uses only the command line and the csv
module, not kneesim's module: the venv's numpy is the opensim wheel's (2.x)."""

import csv

import pytest

from conftest import run_cli

opensim = pytest.importorskip("opensim", reason="the opensim package (PyPI) is not installed")

# The exports and results.csv hold 10 significant digits.
TEN_DIGITS = 5e-10 * (1 + 1e-6)
# The exported angles are recomputed from results.csv's 10-digit rotation matrices
# (entries off by up to 5e-10): a few times 5e-10 rad, about 3e-8 deg; 1e-7 deg.
POSE_ROUNDING_DEG = 1e-7
KINEMATICS = ["time", "knee_flex_r", "knee_add_r", "knee_rot_r", "knee_tx_r", "knee_ty_r", "knee_tz_r",
              "pf_flex_r", "pf_rot_r", "pf_tilt_r", "pf_tx_r", "pf_ty_r", "pf_tz_r"]


@pytest.fixture(scope="module")
def exported(cli_run, scratch):
    out = scratch / "opensim"
    run_cli("export", cli_run, "--out", out)
    with open(cli_run / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return out, rows


def labels(storage):
    names = storage.getColumnLabels()
    return [names.get(i) for i in range(names.getSize())]


def column(table, name):
    values = table.getDependentColumn(name)
    return [values[i] for i in range(values.size())]


def test_storage_reads_kinematics(exported):
    out, rows = exported
    storage = opensim.Storage(str(out / "kinematics.mot"))
    assert labels(storage) == KINEMATICS
    assert storage.isInDegrees()
    assert storage.getSize() == len(rows)
    times = opensim.ArrayDouble()
    storage.getTimeColumn(times)
    assert [times.get(i) for i in range(times.getSize())] == pytest.approx(
        [float(r["time_s"]) for r in rows], rel=TEN_DIGITS)
    flex = opensim.ArrayDouble()
    storage.getDataColumn("knee_flex_r", flex)
    # knee_flex_r is the knee flexion theta (docs/opensim-export.md).
    assert [flex.get(i) for i in range(flex.getSize())] == pytest.approx(
        [float(r["flexion_deg"]) for r in rows], rel=0, abs=POSE_ROUNDING_DEG)


def test_time_series_table_reads_kinematics(exported):
    out, rows = exported
    table = opensim.TimeSeriesTable(str(out / "kinematics.mot"))
    assert table.getNumRows() == len(rows)
    assert list(table.getColumnLabels()) == KINEMATICS[1:]
    assert table.getTableMetaDataAsString("inDegrees") == "yes"
    assert column(table, "pf_rot_r") == pytest.approx([float(r["patella_spin_deg"]) for r in rows], rel=0, abs=POSE_ROUNDING_DEG)
    assert column(table, "pf_tilt_r") == pytest.approx([float(r["patella_tilt_deg"]) for r in rows], rel=0, abs=POSE_ROUNDING_DEG)


def test_forces(exported):
    out, rows = exported
    storage = opensim.Storage(str(out / "forces.sto"))
    assert not storage.isInDegrees()
    assert storage.getSize() == len(rows)
    table = opensim.TimeSeriesTable(str(out / "forces.sto"))
    assert table.getTableMetaDataAsString("inDegrees") == "no"
    names = list(table.getColumnLabels())
    for sto, csv_column in (("pf_contact_force", "pf_force_N"), ("pt_force", "pt_force_N"),
                            ("tf_contact_force_medial", "medial_force_N"),
                            ("tf_contact_force_y", "contact_z_N"), ("tf_contact_moment_z", "M_x_Nm")):
        assert sto in names
        assert column(table, sto) == pytest.approx([float(r[csv_column]) for r in rows], rel=TEN_DIGITS, abs=1e-12), sto
