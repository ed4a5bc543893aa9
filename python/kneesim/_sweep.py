"""Parameter sweeps: many runs of one activity that differ in parameters."""

from __future__ import annotations

import csv
import json
import numbers
import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np

from . import _kneesim


def _value_text(value: Any) -> str:
    """A value as the text the parameter registry parses (NumPy scalars included)."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return str(value)


class Sweep:
    """A sweep folder's summary: ``rows`` (summary.csv as dicts of text, one per case
    in case order, columns as docs/usage.md lists them: case, key, the swept keys,
    status, wall_time_s, the peaks, error), ``cases`` (each case's key, status,
    error, assignments and its summary.json as a dict) and ``to_pandas()``."""

    def __init__(self, path: str, cases: list[dict[str, Any]]) -> None:
        self.path = path
        self.cases = cases
        with open(os.path.join(path, "summary.csv"), newline="", encoding="utf-8") as f:
            self.rows: list[dict[str, str]] = list(csv.DictReader(f))

    @property
    def complete(self) -> bool:
        """True when every case completed."""
        return all(c["status"] == "complete" for c in self.cases)

    def case_folder(self, case: int) -> str:
        """The results folder of case number `case` (read it with read_results)."""
        return os.path.join(self.path, "cases", self.cases[case]["key"])

    def to_pandas(self):
        """summary.csv as a pandas DataFrame."""
        import pandas as pd
        return pd.read_csv(os.path.join(self.path, "summary.csv"))

    def __len__(self) -> int:
        return len(self.cases)

    def __repr__(self) -> str:
        done = sum(c["status"] == "complete" for c in self.cases)
        return f"<kneesim.Sweep {self.path!r}: {done}/{len(self.cases)} cases complete>"


def sweep(out: "str | os.PathLike[str]", *, grid: Optional[Mapping[str, Union[str, Sequence[Any]]]] = None,
          cases: Union[None, str, "os.PathLike[str]", Sequence[Mapping[str, Any]]] = None,
          model=None, loads=None, workers: int = 0, force: bool = False, strict: bool = False,
          check_placement: bool = True, shard: tuple[int, int] = (0, 1)) -> Sweep:
    """Runs a parameter sweep as ``kneesim sweep`` does, into `out` (summary.csv,
    cases/HASH/ per case), on `workers` threads (0: every core; the GIL is released).

    grid: {key: values}; values a list (numbers or texts) or the text
    "v1,v2,..." or "start:step:stop"; the cartesian product, the last key varying
    fastest. cases: a list of {key: value} dicts, or a CSV table of cases (a header of
    keys, a row per case). model: a :class:`kneesim.Model` (default: the built-in
    implant, default parameters); loads: a LoadSeries or an activity name (default
    the knee bend).

    Resumable: a case finished before (same configuration and inputs: the same
    folder) is skipped, so calling it again after an interruption runs only the rest.
    A failing case does not raise: its status and error are in its row.
    """
    from . import Model, activity  # the package's own, at call time
    model = model if model is not None else Model()
    if loads is None:
        loads = "knee-bend"
    if isinstance(loads, str):
        loads = activity(loads)
    grid_texts: list[str] = []
    for key, values in (grid or {}).items():
        text = values if isinstance(values, str) else ",".join(_value_text(v) for v in values)
        grid_texts.append(f"{key}={text}")
    case_list: list[list[tuple[str, str]]] = []
    cases_file = ""
    if isinstance(cases, (str, os.PathLike)):
        cases_file = os.fspath(cases)
    elif cases is not None:
        case_list = [[(str(k), _value_text(v)) for k, v in c.items()] for c in cases]
    path = os.fspath(out)
    results = _kneesim.sweep(model._model, loads, grid_texts, case_list, cases_file, path, int(workers),
                             bool(force), bool(strict), bool(check_placement), int(shard[0]), int(shard[1]))
    for r in results:
        r["summary"] = json.loads(r.pop("summary_json"))
    return Sweep(path, results)



class Study:
    """A study folder (``kneesim study``; docs/studies.md): ``cases`` (specimen,
    configuration, key, status, error, in case order), ``statistics_written``,
    ``warnings``, ``report`` (study.json as a dict, once the statistics are written),
    ``case_folder(i)``, and ``statistics(name)``: DIR/statistics/NAME.csv as a pandas
    DataFrame."""

    def __init__(self, path: str, result: dict) -> None:
        self.path = path
        self.name: str = result["name"]
        self.cases: list[dict[str, Any]] = list(result["cases"])
        self.statistics_written: bool = result["statistics_written"]
        self.warnings: list[str] = list(result["warnings"])
        self.report: dict[str, Any] = {}
        if self.statistics_written:
            with open(os.path.join(path, "study.json"), encoding="utf-8") as f:
                self.report = json.load(f)

    def case_folder(self, case: int) -> str:
        return os.path.join(self.path, "cases", self.cases[case]["key"])

    def statistics(self, name: str):
        import pandas as pd
        return pd.read_csv(os.path.join(self.path, "statistics", name if name.endswith(".csv") else name + ".csv"))

    def __repr__(self) -> str:
        done = sum(c["status"] == "complete" for c in self.cases)
        return f"<kneesim.Study {self.name!r} {self.path!r}: {done}/{len(self.cases)} cases complete>"


def study(file: "str | os.PathLike[str]", out: "str | os.PathLike[str]", *, workers: int = 0,
          force: bool = False, shard: tuple[int, int] = (0, 1)) -> Study:
    """Runs a paired study as ``kneesim study FILE --out DIR`` does (without its
    figures; ``kneesim plot``-style figures: ``kneesim study`` or
    plot/kneesim_study_plot.py): every specimen in every configuration on `workers`
    threads (0: every core; the GIL is released), then the statistics
    (DIR/statistics/*.csv), study.json and report.md. Resumable like a sweep: finished
    cases are skipped. Raises InputError naming the study file's line, key and value."""
    path = os.fspath(out)
    result = _kneesim.study(os.fspath(file), path, int(workers), bool(force), int(shard[0]), int(shard[1]))
    return Study(path, result)
