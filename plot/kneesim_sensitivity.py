#!/usr/bin/env python3
"""Global sensitivity of kneesim's results to its parameters, with SALib.

    python3 kneesim_sensitivity.py sample DIR     writes DIR/sensitivity/samples.csv
    python3 kneesim_sensitivity.py analyze DIR    writes the indices, figures and report

(what `kneesim sensitivity ... --out DIR` runs; docs/sensitivity.md). DIR/sensitivity/
problem.json, written by the command, names the method, the parameter keys with their
ranges, the sample size, the seed, the bootstrap resamples and the outputs.

  sample: the design of SALib (Herman & Usher 2017, J Open Source Softw 2:97):
    - morris: r trajectories of k + 1 points on a p-level grid (Morris 1991,
      Technometrics 33:161; Campolongo et al. 2007, Environ Model Softw 22:1509, mu*);
    - sobol: Saltelli's scheme of N (k + 2) points on Sobol' sequences (Saltelli 2002,
      Comput Phys Commun 145:280; Saltelli et al. 2010, Comput Phys Commun 181:259),
      first-order and total indices only.
    The rows go to samples.csv, one column per key: `kneesim sweep --cases` reads it.
  analyze: reads DIR/summary.csv (a sweep's, one row per case, in the samples' order)
    and, per output column, computes
    - morris: mu, mu* and sigma of the elementary effects, with the bootstrap
      confidence interval of mu*;
    - sobol: S1 and ST with their bootstrap confidence intervals;
    then writes DIR/sensitivity/indices.csv (one row per output and key),
    indices.json, figures/NAME.png and .svg (the indices with their intervals, per
    output) and report.md.

Only SALib (1.4, which runs on Debian 12's NumPy 1.24), numpy, matplotlib (Agg) and
the standard library are used. Exit codes: 0 written, 2 bad input (the message names
the file), 3 SALib, numpy or matplotlib missing.
"""

import csv
import json
import math
import os
import sys
import warnings

EXIT_BAD_INPUT = 2
EXIT_MISSING_MODULE = 3
CONFIDENCE_LEVEL = 0.95

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from SALib.analyze import morris as morris_analyze
    from SALib.analyze import sobol as sobol_analyze
    from SALib.sample import morris as morris_sample
    from SALib.sample import saltelli as saltelli_sample

    IMPORT_ERROR = None
except ImportError as error:  # reported by main(), so that the CLI can say what to install
    IMPORT_ERROR = error


class BadInput(Exception):
    """A problem with an input file; the message names it."""


def read_problem(folder):
    path = os.path.join(folder, "sensitivity", "problem.json")
    try:
        with open(path, encoding="utf-8") as f:
            problem = json.load(f)
    except OSError as error:
        raise BadInput(f"{path}: cannot read: {error.strerror}") from None
    except json.JSONDecodeError as error:
        raise BadInput(f"{path}: line {error.lineno}: not JSON: {error.msg}") from None
    for field in ("method", "parameters", "sample_size", "seed", "outputs"):
        if field not in problem:
            raise BadInput(f"{path}: no field '{field}'")
    if problem["method"] not in ("morris", "sobol"):
        raise BadInput(f"{path}: field 'method': '{problem['method']}' is neither morris nor sobol")
    return problem


def salib_problem(problem):
    """SALib's problem dictionary: names and [low, high] bounds."""
    return {
        "num_vars": len(problem["parameters"]),
        "names": [p["key"] for p in problem["parameters"]],
        "bounds": [[p["low"], p["high"]] for p in problem["parameters"]],
    }


def design(problem):
    """The sample matrix (rows: cases, columns: the problem's keys)."""
    sp = salib_problem(problem)
    if problem["method"] == "morris":
        return morris_sample.sample(sp, problem["sample_size"], num_levels=problem.get("levels", 4),
                                    seed=problem["seed"])
    # Saltelli's points are a Sobol' sequence: deterministic, the seed unused. (SALib
    # 1.4 warns that the module moves to SALib.sample.sobol in 1.5, which needs NumPy 2.)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        return saltelli_sample.sample(sp, problem["sample_size"], calc_second_order=False)


def indices(problem, X, Y):
    """The indices of one output: a dict of lists, one entry per key."""
    sp = salib_problem(problem)
    resamples = problem.get("bootstrap_resamples", 1000)
    if problem["method"] == "morris":
        r = morris_analyze.analyze(sp, X, Y, conf_level=CONFIDENCE_LEVEL, num_resamples=resamples,
                                   num_levels=problem.get("levels", 4), seed=problem["seed"])
        return {"mu": list(r["mu"]), "mu_star": list(r["mu_star"]), "sigma": list(r["sigma"]),
                "mu_star_conf": list(r["mu_star_conf"])}
    r = sobol_analyze.analyze(sp, Y, calc_second_order=False, num_resamples=resamples,
                              conf_level=CONFIDENCE_LEVEL, seed=problem["seed"])
    return {"S1": list(r["S1"]), "S1_conf": list(r["S1_conf"]), "ST": list(r["ST"]), "ST_conf": list(r["ST_conf"])}


def write_samples(folder, problem, X):
    path = os.path.join(folder, "sensitivity", "samples.csv")
    with open(path + ".partial", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow([p["key"] for p in problem["parameters"]])
        for row in X:
            w.writerow([repr(float(v)) for v in row])
    os.replace(path + ".partial", path)
    return path


def read_summary(folder, problem, case_count):
    """The summary's output columns, rows in case order; a bad or incomplete case is an error."""
    path = os.path.join(folder, "summary.csv")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as error:
        raise BadInput(f"{path}: cannot read: {error.strerror}") from None
    by_case = {}
    for line, row in enumerate(rows, start=2):
        try:
            by_case[int(row["case"])] = (line, row)
        except (KeyError, ValueError):
            raise BadInput(f"{path}: line {line}: no case number") from None
    missing = [i for i in range(case_count) if i not in by_case]
    if missing:
        raise BadInput(f"{path}: {len(missing)} of the {case_count} cases are missing (first: case {missing[0]})")
    outputs = {}
    for name in problem["outputs"]:
        values = []
        for i in range(case_count):
            line, row = by_case[i]
            if row.get("status") != "complete":
                raise BadInput(f"{path}: line {line}: case {i} is '{row.get('status')}', not complete: "
                               "the indices need every case")
            if name not in row:
                raise BadInput(f"{path}: no column '{name}' (an output must be a summary.csv column)")
            try:
                value = float(row[name])
            except ValueError:
                raise BadInput(f"{path}: line {line}: column '{name}': '{row[name]}' is not a number "
                               "(moment RMSEs need a load file with measured moments)") from None
            if not math.isfinite(value):
                raise BadInput(f"{path}: line {line}: column '{name}' is {row[name]}")
            values.append(value)
        outputs[name] = np.array(values)
    return outputs


def read_samples(folder):
    path = os.path.join(folder, "sensitivity", "samples.csv")
    try:
        return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as error:
        raise BadInput(f"{path}: cannot read the samples: {error}") from None


def draw(folder, problem, name, result):
    keys = [p["key"] for p in problem["parameters"]]
    figure = Figure(figsize=(8.5, 0.5 + 0.45 * len(keys) + 1.2))
    axes = figure.subplots()
    y = np.arange(len(keys))
    if problem["method"] == "morris":
        axes.barh(y, result["mu_star"], xerr=result["mu_star_conf"], color="tab:blue", capsize=3, label="mu*")
        axes.plot(result["sigma"], y, "o", color="tab:orange", label="sigma")
        axes.set_xlabel(f"mu* and sigma of the elementary effects on {name}, per full range of each key")
    else:
        axes.barh(y - 0.2, result["S1"], height=0.4, xerr=result["S1_conf"], capsize=3, label="S1 (first order)")
        axes.barh(y + 0.2, result["ST"], height=0.4, xerr=result["ST_conf"], capsize=3, label="ST (total)")
        axes.set_xlabel(f"Sobol' index of {name}")
    axes.set_yticks(y, keys)
    axes.invert_yaxis()
    axes.legend(loc="lower right", fontsize="small")
    axes.set_title(f"{problem['method']}: {name} ({int(CONFIDENCE_LEVEL * 100)} % bootstrap intervals)",
                   fontsize="medium")
    figure.tight_layout()
    out = os.path.join(folder, "sensitivity", "figures")
    os.makedirs(out, exist_ok=True)
    matplotlib.rcParams["svg.hashsalt"] = "kneesim"
    for ext in ("png", "svg"):
        figure.savefig(os.path.join(out, f"{name}.{ext}"), dpi=120, metadata={"Date": None} if ext == "svg" else None)
    return f"figures/{name}.png"


def analyze(folder):
    problem = read_problem(folder)
    X = read_samples(folder)
    keys = [p["key"] for p in problem["parameters"]]
    if X.shape[1] != len(keys):
        raise BadInput(f"{os.path.join(folder, 'sensitivity', 'samples.csv')}: {X.shape[1]} columns, "
                       f"the problem has {len(keys)} keys")
    outputs = read_summary(folder, problem, X.shape[0])
    table, report = [], []
    method = problem["method"]
    columns = ["mu", "mu_star", "mu_star_conf", "sigma"] if method == "morris" else ["S1", "S1_conf", "ST", "ST_conf"]
    report.append(f"# Sensitivity: {method}, {len(keys)} keys, {X.shape[0]} cases\n")
    report.append("Indices with their 95 % bootstrap confidence intervals "
                  f"({problem.get('bootstrap_resamples', 1000)} resamples); docs/sensitivity.md says how to read them.\n")
    results = {}
    for name, Y in outputs.items():
        result = indices(problem, X, Y)
        results[name] = result
        figure = draw(folder, problem, name, result)
        report.append(f"## {name}\n")
        report.append("| key | " + " | ".join(columns) + " |")
        report.append("|---" * (len(columns) + 1) + "|")
        for k, key in enumerate(keys):
            values = [result[c][k] for c in columns]
            table.append([name, key] + values)
            report.append(f"| {key} | " + " | ".join(f"{v:.4g}" for v in values) + " |")
        report.append(f"\n![{name}]({figure})\n")
    base = os.path.join(folder, "sensitivity")
    with open(os.path.join(base, "indices.csv.partial"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["output", "key"] + columns)
        for row in table:
            w.writerow(row[:2] + [repr(float(v)) for v in row[2:]])
    os.replace(os.path.join(base, "indices.csv.partial"), os.path.join(base, "indices.csv"))
    with open(os.path.join(base, "indices.json"), "w", encoding="utf-8") as f:
        json.dump({"method": method, "keys": keys, "cases": int(X.shape[0]), "confidence_level": CONFIDENCE_LEVEL,
                   "outputs": results}, f, indent=1, sort_keys=True)
    with open(os.path.join(base, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(report) + "\n")
    return os.path.join(base, "report.md")


def main(argv):
    if len(argv) != 3 or argv[1] not in ("sample", "analyze"):
        print(__doc__, file=sys.stderr)
        return EXIT_BAD_INPUT
    if IMPORT_ERROR is not None:
        print(f"kneesim_sensitivity.py: {IMPORT_ERROR} (needs SALib 1.4, numpy and matplotlib: "
              "bash tools/setup.sh installs them)", file=sys.stderr)
        return EXIT_MISSING_MODULE
    try:
        if argv[1] == "sample":
            problem = read_problem(argv[2])
            write_samples(argv[2], problem, design(problem))
        else:
            analyze(argv[2])
    except BadInput as error:
        print(f"kneesim_sensitivity.py: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
