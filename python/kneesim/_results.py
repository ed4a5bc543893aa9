"""Runs and results folders as NumPy arrays and pandas data frames."""

from __future__ import annotations

import json
import os
from typing import Any, Optional

import numpy as np

from . import _kneesim


def _read_json(path: str) -> Optional[dict]:
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


class Run:
    """A run's results: results.csv's columns as NumPy arrays (units in the column
    names, docs/results-columns.md), summary.json as a dict and the validation table
    as a list of dicts.

    ``run["pf_force_N"]`` is a column (shape (samples,)); ``run.data`` all of them
    (samples, columns) in ``run.columns`` order; ``run.to_pandas()`` a DataFrame.
    """

    def __init__(self, path: str, columns: list[str], data: np.ndarray, complete: bool,
                 error: str, summary: Optional[dict]) -> None:
        self.path: str = path
        self.columns: list[str] = list(columns)
        self.data: np.ndarray = data
        self.complete: bool = complete
        self.error: str = error
        self.summary: dict[str, Any] = summary or {}
        self.implausible: bool = False
        self.wall_time_s: Optional[float] = None
        self.run_key: Optional[str] = None
        self._index = {name: i for i, name in enumerate(self.columns)}

    @classmethod
    def _from_outcome(cls, path: str, outcome: dict) -> "Run":
        summary = _read_json(os.path.join(path, "summary.json"))
        run = cls(path, outcome["columns"], outcome["data"], outcome["complete"], outcome["error"], summary)
        run.implausible = outcome["implausible"]
        return run

    @property
    def validation(self) -> list[dict[str, Any]]:
        """The validation table against the published values (shipped activities
        only; summary.json "validation"): quantity, kneesim, published model, in
        vivo, band and whether the value lies inside it."""
        return list(self.summary.get("validation", []))

    @property
    def samples(self) -> int:
        """Number of solved samples (rows)."""
        return int(self.data.shape[0])

    def __getitem__(self, column: str) -> np.ndarray:
        try:
            return self.data[:, self._index[column]]
        except KeyError:
            raise KeyError(f"no column {column!r} in {self.path}/results.csv "
                           "(docs/results-columns.md lists them)") from None

    def __contains__(self, column: str) -> bool:
        return column in self._index

    def to_pandas(self):
        """results.csv as a pandas DataFrame, one row per solved sample."""
        import pandas as pd
        return pd.DataFrame(self.data, columns=self.columns)

    def __repr__(self) -> str:
        state = "complete" if self.complete else "incomplete"
        return f"<kneesim.Run {self.path!r}: {self.samples} samples, {state}>"


def read_results(dir: "str | os.PathLike[str]") -> Run:
    """A results folder (``kneesim run --out DIR``, :meth:`Model.run`) as a
    :class:`Run`, including an incomplete one: its solved rows, ``complete`` False
    and summary.json's ``error`` (an empty summary when the run was killed before
    writing one). Raises InputError naming the file, line and column of a bad
    results.csv."""
    path = os.fspath(dir)
    table = _kneesim.read_results_csv(os.path.join(path, "results.csv"))
    summary = _read_json(os.path.join(path, "summary.json"))
    complete = _kneesim.is_run_complete(path)
    error = (summary or {}).get("error", "")
    return Run(path, table["columns"], table["data"], complete, error, summary)
