# Typing stubs of the kneesim package (the docstrings are in the .py files).
import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
import pandas

_Path = Union[str, os.PathLike[str]]

__version__: str

class InputError(ValueError):
    file: str
    location: str
    line: Optional[int]
    column: Optional[str]
    key: Optional[str]
    value: Optional[str]

class NumericalError(RuntimeError): ...

class LoadSeries:
    source: str
    path: str
    activity: str
    description: str
    has_moments: bool
    ignored_columns: list[str]
    time_s: npt.NDArray[np.float64]
    flexion_deg: npt.NDArray[np.float64]
    F_B_T_N: npt.NDArray[np.float64]
    M_B_T_Nm: npt.NDArray[np.float64]
    def __len__(self) -> int: ...
    def head(self, n: int) -> LoadSeries: ...

class Run:
    path: str
    columns: list[str]
    data: npt.NDArray[np.float64]
    complete: bool
    error: str
    summary: dict[str, Any]
    implausible: bool
    wall_time_s: Optional[float]
    run_key: Optional[str]
    @property
    def validation(self) -> list[dict[str, Any]]: ...
    @property
    def samples(self) -> int: ...
    def __getitem__(self, column: str) -> npt.NDArray[np.float64]: ...
    def __contains__(self, column: str) -> bool: ...
    def to_pandas(self) -> pandas.DataFrame: ...

class Sweep:
    path: str
    cases: list[dict[str, Any]]
    rows: list[dict[str, str]]
    @property
    def complete(self) -> bool: ...
    def case_folder(self, case: int) -> str: ...
    def to_pandas(self) -> pandas.DataFrame: ...
    def __len__(self) -> int: ...

class Model:
    def __init__(self, implant: str = ..., parameters: Optional[Mapping[str, Any]] = ...,
                 config: Optional[_Path] = ...) -> None: ...
    @property
    def implant(self) -> str: ...
    @property
    def parameters(self) -> dict[str, str]: ...
    @property
    def configuration_toml(self) -> str: ...
    @property
    def inputs(self) -> list[tuple[str, str]]: ...
    def run(self, loads: Union[LoadSeries, str], out: Optional[_Path] = ..., progress: bool = ..., *,
            resume: bool = ..., force: bool = ..., vtk_every: int = ..., strict: bool = ...,
            check_placement: bool = ..., checkpoint_every_s: float = ...) -> Run: ...

def parameters() -> list[dict[str, str]]: ...
def default_configuration() -> str: ...
def data_folders() -> tuple[str, str]: ...
def activities() -> list[str]: ...
def activity(name: str) -> LoadSeries: ...
def load_series(path: _Path, side: str = ..., force_on: str = ..., body_weight_N: float = ...) -> LoadSeries: ...
def read_results(dir: _Path) -> Run: ...
def sweep(out: _Path, *, grid: Optional[Mapping[str, Union[str, Sequence[Any]]]] = ...,
          cases: Union[None, _Path, Sequence[Mapping[str, Any]]] = ..., model: Optional[Model] = ...,
          loads: Union[None, LoadSeries, str] = ..., workers: int = ..., force: bool = ..., strict: bool = ...,
          check_placement: bool = ..., shard: tuple[int, int] = ...) -> Sweep: ...
def convert(values: npt.ArrayLike, from_: str = ..., to: str = ..., *, degrees: bool = ..., unwrap: bool = ...,
            gimbal_lock: str = ..., gimbal_tolerance: float = ...,
            orthonormality_tolerance: float = ...) -> npt.NDArray[np.float64]: ...
def read_vtp(path: _Path) -> dict[str, Any]: ...

class Study:
    path: str
    name: str
    cases: list[dict[str, Any]]
    statistics_written: bool
    warnings: list[str]
    report: dict[str, Any]
    def case_folder(self, case: int) -> str: ...
    def statistics(self, name: str) -> pandas.DataFrame: ...

def study(file: _Path, out: _Path, *, workers: int = ..., force: bool = ..., shard: tuple[int, int] = ...) -> Study: ...
