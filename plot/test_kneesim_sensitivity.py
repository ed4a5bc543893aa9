#!/usr/bin/env python3
"""Tests of plot/kneesim_sensitivity.py against functions whose indices are known in
closed form (run by CTest, see tests/CMakeLists.txt):

  - Sobol' first-order and total indices of the Ishigami function (Ishigami & Homma
    1990; the closed forms in Saltelli et al. 2008, "Global Sensitivity Analysis: The
    Primer", section 4.9): each estimate within three bootstrap standard errors of the
    exact value, with three errors below 0.1, well under the 0.24 that separates S1
    from ST for x1 and x3;
  - Morris elementary effects of a linear function: mu* = |c_i| (high_i - low_i) and
    sigma = 0 exactly, whatever the trajectories;
  - the analysis step end to end on a made-up sweep folder, and its refusals;
  - `kneesim sensitivity` itself (KNEESIM_CLI, the executable; KNEESIM_TEST_LOADS, a
    load file whose first 40 samples it runs): its indices equal the elementary effects recomputed here from
    samples.csv and summary.csv (so every case's result sits in its own row), a
    second run solves nothing again, and bad options are refused with exit code 3.
"""

import csv
import importlib.util
import json
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location("kneesim_sensitivity", os.path.join(HERE, "kneesim_sensitivity.py"))
ks = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ks)

A, B = 7.0, 0.1  # the Ishigami function's usual constants


def ishigami(X):
    return np.sin(X[:, 0]) + A * np.sin(X[:, 1]) ** 2 + B * X[:, 2] ** 4 * np.sin(X[:, 0])


def ishigami_indices():
    """Exact S1 and ST of the three inputs, uniform on [-pi, pi]."""
    pi = math.pi
    V1 = 0.5 * (1 + B * pi ** 4 / 5) ** 2
    V2 = A ** 2 / 8
    V13 = B ** 2 * pi ** 8 * (1 / 18 - 1 / 50)
    V = V1 + V2 + V13
    return [V1 / V, V2 / V, 0.0], [(V1 + V13) / V, V2 / V, V13 / V]


def problem(method, keys, bounds, sample_size, outputs=("y",)):
    return {"method": method, "sample_size": sample_size, "seed": 7, "levels": 4, "bootstrap_resamples": 1000,
            "parameters": [{"key": k, "low": lo, "high": hi} for k, (lo, hi) in zip(keys, bounds)],
            "outputs": list(outputs)}


class SobolOnIshigami(unittest.TestCase):
    def test_first_order_and_total_indices(self):
        p = problem("sobol", ["x1", "x2", "x3"], [(-math.pi, math.pi)] * 3, 4096)
        X = ks.design(p)
        self.assertEqual(X.shape, (4096 * 5, 3))  # N (k + 2) without second order
        r = ks.indices(p, X, ishigami(X))
        S1, ST = ishigami_indices()
        for name, exact in (("S1", S1), ("ST", ST)):
            for i in range(3):
                standard_error = r[name + "_conf"][i] / 1.959964
                with self.subTest(index=name, input=i + 1):
                    # Three errors well below the gaps the check must see (S1 and ST of
                    # x1 differ by 0.24, and so do S1 and ST of x3).
                    self.assertLess(3 * standard_error, 0.1)
                    self.assertLess(abs(r[name][i] - exact[i]), 3 * standard_error + 1e-12)


class MorrisOnLinear(unittest.TestCase):
    def test_elementary_effects_are_the_slopes_times_the_ranges(self):
        c = np.array([2.0, -0.5, 0.0])
        bounds = [(0.0, 10.0), (100.0, 300.0), (-1.0, 1.0)]
        p = problem("morris", ["a", "b", "c"], bounds, 12)
        X = ks.design(p)
        self.assertEqual(X.shape, (12 * 4, 3))  # r (k + 1)
        r = ks.indices(p, X, X @ c)
        for i, (lo, hi) in enumerate(bounds):
            with self.subTest(input=i):
                self.assertAlmostEqual(r["mu_star"][i], abs(c[i]) * (hi - lo), places=9)
                self.assertAlmostEqual(r["mu"][i], c[i] * (hi - lo), places=9)
                self.assertAlmostEqual(r["sigma"][i], 0.0, places=9)


class AnalyzeFolder(unittest.TestCase):
    def make_folder(self, method, sample_size, status="complete"):
        folder = tempfile.mkdtemp(prefix="kneesim-sensitivity-test-")
        os.makedirs(os.path.join(folder, "sensitivity"))
        p = problem(method, ["k.a_mm", "k.b_N"], [(0.0, 1.0), (10.0, 20.0)], sample_size, ["peak_y_N", "z"])
        with open(os.path.join(folder, "sensitivity", "problem.json"), "w") as f:
            json.dump(p, f)
        X = ks.design(p)
        ks.write_samples(folder, p, X)
        X = ks.read_samples(folder)  # what the sweep ran: the CSV's digits
        with open(os.path.join(folder, "summary.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["case", "key", "k.a_mm", "k.b_N", "status", "peak_y_N", "z"])
            for i, x in enumerate(X):
                w.writerow([i, f"h{i}", x[0], x[1], status if i == 3 else "complete", 3 * x[0] + 0.1 * x[1], x[1] ** 2])
        return folder

    def test_writes_indices_figures_and_report(self):
        folder = self.make_folder("morris", 6)
        report = ks.analyze(folder)
        with open(os.path.join(folder, "sensitivity", "indices.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["output"], r["key"]) for r in rows],
                         [("peak_y_N", "k.a_mm"), ("peak_y_N", "k.b_N"), ("z", "k.a_mm"), ("z", "k.b_N")])
        self.assertAlmostEqual(float(rows[0]["mu_star"]), 3.0, places=6)
        self.assertAlmostEqual(float(rows[1]["mu_star"]), 1.0, places=6)  # 0.1 N per N over 10 N
        self.assertAlmostEqual(float(rows[2]["mu_star"]), 0.0, places=9)
        for name in ("peak_y_N", "z"):
            self.assertTrue(os.path.isfile(os.path.join(folder, "sensitivity", "figures", name + ".png")))
        with open(report) as f:
            self.assertIn("## peak_y_N", f.read())

    def test_refuses_an_incomplete_case_and_a_missing_column(self):
        folder = self.make_folder("sobol", 8, status="failed")
        with self.assertRaisesRegex(ks.BadInput, r"summary.csv: line 5: case 3 is 'failed'"):
            ks.analyze(folder)
        folder = self.make_folder("morris", 4)
        with open(os.path.join(folder, "sensitivity", "problem.json")) as f:
            p = json.load(f)
        p["outputs"] = ["peak_nothing_N"]
        with open(os.path.join(folder, "sensitivity", "problem.json"), "w") as f:
            json.dump(p, f)
        with self.assertRaisesRegex(ks.BadInput, r"no column 'peak_nothing_N'"):
            ks.analyze(folder)


CLI = os.environ.get("KNEESIM_CLI", "")
LOADS = os.environ.get("KNEESIM_TEST_LOADS", "")


@unittest.skipUnless(CLI and LOADS, "needs KNEESIM_CLI and KNEESIM_TEST_LOADS (set by CTest)")
class Command(unittest.TestCase):
    KEYS = [("patellar_tendon.stiffness_N_per_mm", 300.0, 1000.0), ("collaterals.mcl_stiffness_N_per_mm", 40.0, 80.0)]

    @classmethod
    def setUpClass(cls):
        # The first 40 samples of the load file: a few seconds per case.
        cls.loads = os.path.join(tempfile.mkdtemp(prefix="kneesim-sensitivity-loads-"), "loads.csv")
        with open(LOADS) as f, open(cls.loads, "w") as out:
            data_rows = 0
            for line in f:
                is_data = not line.startswith("#") and line[:1].isdigit()
                if is_data and data_rows == 40:
                    break
                data_rows += is_data
                out.write(line)

    def run_cli(self, folder, *extra):
        args = [CLI, "sensitivity", "--loads", self.loads, "--method", "morris", "--trajectories", "2", "--quiet",
                "--workers", "2", "--out", folder, "--output", "peak_pf_force_N", "--output",
                "peak_total_tibial_force_N"]
        for key, lo, hi in self.KEYS:
            args += ["--param", f"{key}={lo}:{hi}"]
        return subprocess.run(args + list(extra), capture_output=True, text=True, timeout=600)

    def test_indices_are_the_cases_elementary_effects(self):
        folder = os.path.join(tempfile.mkdtemp(prefix="kneesim-sensitivity-cli-"), "out")
        done = self.run_cli(folder)
        self.assertEqual(done.returncode, 0, done.stderr)
        X = ks.read_samples(folder)
        with open(os.path.join(folder, "summary.csv")) as f:
            rows = {int(r["case"]): r for r in csv.DictReader(f)}
        with open(os.path.join(folder, "sensitivity", "indices.csv")) as f:
            table = {(r["output"], r["key"]): r for r in csv.DictReader(f)}
        k = len(self.KEYS)
        for output in ("peak_pf_force_N", "peak_total_tibial_force_N"):
            effects = [[] for _ in range(k)]
            for start in range(0, X.shape[0], k + 1):  # one trajectory: k steps of one key each
                for j in range(start, start + k):
                    step = X[j + 1] - X[j]
                    (moved,) = np.nonzero(step)[0]
                    key, lo, hi = self.KEYS[moved]
                    # The case's own row: its summary.csv key columns hold its sample.
                    self.assertAlmostEqual(float(rows[j + 1][key]), X[j + 1][moved], places=6)
                    dy = float(rows[j + 1][output]) - float(rows[j][output])
                    effects[moved].append(dy / (step[moved] / (hi - lo)))
            for i, (key, lo, hi) in enumerate(self.KEYS):
                with self.subTest(output=output, key=key):
                    mu_star = float(table[(output, key)]["mu_star"])
                    self.assertAlmostEqual(mu_star, float(np.mean(np.abs(effects[i]))),
                                           delta=1e-9 * max(1.0, abs(mu_star)))
        # Again: every case is found done, and the indices are the same.
        before = {name: os.path.getmtime(os.path.join(folder, "cases", name, "results.csv"))
                  for name in os.listdir(os.path.join(folder, "cases"))}
        with open(os.path.join(folder, "sensitivity", "indices.csv")) as f:
            first = f.read()
        again = self.run_cli(folder)
        self.assertEqual(again.returncode, 0, again.stderr)
        after = {name: os.path.getmtime(os.path.join(folder, "cases", name, "results.csv")) for name in before}
        self.assertEqual(before, after)
        with open(os.path.join(folder, "sensitivity", "indices.csv")) as f:
            self.assertEqual(f.read(), first)

    def test_bad_options_are_refused_naming_them(self):
        folder = os.path.join(tempfile.mkdtemp(prefix="kneesim-sensitivity-cli-"), "out")
        cases = [(["--param", "patellar_tendon.stifness=1:2"], "patellar_tendon.stifness"),
                 (["--param", "patellar_tendon.lines=1:4"], "not a real-valued parameter"),
                 (["--param", "collaterals.lcl_stiffness_N_per_mm=80:40"], "LOW must be below HIGH"),
                 (["--param", "collaterals.lcl_stiffness_N_per_mm=-5:40"], "out of range"),
                 (["--output", "peak_nothing_N"], "not a summary.csv column"),
                 (["--levels", "3"], "even number")]
        for extra, message in cases:
            with self.subTest(option=" ".join(extra)):
                done = self.run_cli(folder, *extra)
                self.assertEqual(done.returncode, 3, done.stderr)
                self.assertIn(message, done.stderr)
        # A refused option runs no case.
        self.assertFalse(os.path.exists(os.path.join(folder, "cases")))


if __name__ == "__main__":
    unittest.main()
