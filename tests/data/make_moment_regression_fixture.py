#!/usr/bin/env python3
"""Makes tests/data/knee_bend_100_kneesim_moments.csv, the fixture of the moment
regression test (tests/workflow/moment_regression_test.cc).

It is a load file with measured-moment columns, as an instrumented-implant file
(OrthoLoad) has them, but its "measured" moments are kneesim's own: the first 100
samples of loads/knee_bend.csv, run on the built-in implant with the default model,
with Mx, My, Mz = the simulated tibial moments M_x_Nm, M_y_Nm, M_z_Nm of results.csv.
A run on it must reproduce them (RMSE near the solver's moment tolerance), so the test
catches any change to the tibial moments, and it exercises the measured-moment path
(reader, results.csv MB_* columns, RMSE and correlation in summary.json).
Re-make it (and say why in the commit) only when a change to the model is meant to
change the moments:  python3 tests/data/make_moment_regression_fixture.py build/kneesim
"""
import csv
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
cli = sys.argv[1]
samples = 100
with tempfile.TemporaryDirectory() as work:
    loads = os.path.join(work, "loads.csv")
    rows = []
    with open(os.path.join(root, "loads", "knee_bend.csv")) as f:
        lines = [line for line in f if not line.startswith("#")]
    with open(loads, "w") as f:
        f.writelines(lines[: samples + 1])
    subprocess.run([cli, "run", "--quiet", "--loads", loads, "--out", os.path.join(work, "run")], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(work, "run", "results.csv")) as f:
        results = list(csv.DictReader(f))
    version = subprocess.run([cli, "--version"], capture_output=True, text=True).stdout.strip()
out = os.path.join(here, "knee_bend_100_kneesim_moments.csv")
with open(out, "w") as f:
    f.write("# Regression fixture, NOT measured data: the first 100 samples of loads/knee_bend.csv\n"
            "# (a reconstruction, see its header) with Mx, My, Mz = the tibial moments kneesim\n"
            f"# ({version}, default model, built-in implant kneesim-uc-size4) computed for them.\n"
            "# Made by tests/data/make_moment_regression_fixture.py; do not edit by hand.\n")
    f.write("time_s,flexion_deg,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm\n")
    for line, r in zip(lines[1 : samples + 1], results):
        f.write(line.strip() + f",{float(r['M_x_Nm']):.6f},{float(r['M_y_Nm']):.6f},{float(r['M_z_Nm']):.6f}\n")
print("wrote", out)
