"""kneesim from Python: the C++ library of kneesim as a module.

A rigid femoral component revolves with prescribed flexion, the tibial insert
translates freely, the patella is a free body held by tendon springs and contact,
and frictional contact acts on the implant's triangle meshes (docs/model.md). This
package binds the library (the extension ``kneesim._kneesim``); it adds docstrings,
typing and the conversion to pandas, and no model logic.

Units: every number carries its unit in its name, as in results.csv
(docs/results-columns.md): ``flexion_deg``, ``pf_force_N``, ``F_B_T_N``. Frames: G
(global, = tibial frame T at rest: x lateral, y anterior, z proximal; right knee), F
(femur), I (insert), P (patella). Loads are F^B, the force the tibia exerts on the
femur (compression +z).

Example::

    import kneesim
    model = kneesim.Model(implant="kneesim-uc-size4",
                          parameters={"patellar_tendon.stiffness_N_per_mm": 500})
    run = model.run(kneesim.activity("knee-bend"), out="results/kb")
    run["pf_force_N"].max(), run.summary["results"]["peaks"]["pf_force_N"]["value"]
    df = run.to_pandas()

Errors: bad input raises :class:`InputError` (a ValueError) with the attributes
``file``, ``line``, ``column``, ``key`` and ``value``; numerical failures raise
:class:`NumericalError`. A sample that does not converge does not raise: the run is
returned with ``complete == False`` and its ``error``, as the command line reports it.
"""

from __future__ import annotations

import os as _os
import tempfile as _tempfile
from typing import Any, Mapping, Optional, Union

from . import _kneesim
from ._kneesim import InputError, LoadSeries, NumericalError
from ._convert import convert
from ._results import Run, read_results
from ._sweep import Study, Sweep, study, sweep
from ._vtp import read_vtp

__version__: str = _kneesim.__version__

# A wheel carries loads/ and meshes/ in kneesim/data; a build-tree or cmake-installed
# module finds them in the source tree it was built from ($KNEESIM_DATA_DIR overrides).
_kneesim.set_package_data_dir(_os.path.join(_os.path.dirname(__file__), "data"))

__all__ = [
    "InputError", "NumericalError", "LoadSeries", "Model", "Run", "Sweep",
    "activities", "activity", "convert", "data_folders", "default_configuration", "load_series",
    "parameters", "read_results", "read_vtp", "study", "Study", "sweep",
]

PathLike = Union[str, "_os.PathLike[str]"]


def parameters() -> list[dict[str, str]]:
    """Every model parameter: dicts with ``key`` (unit in its name), ``unit`` (as
    text, "" when dimensionless or text), ``type`` ("real", "integer", "text"),
    ``default`` (as text, in that unit) and ``meaning`` (sign, frame, source).
    The same list as ``kneesim parameters`` and docs/configuration.md."""
    return _kneesim.parameters()


def default_configuration() -> str:
    """A complete configuration file (TOML) with every default, as
    ``kneesim parameters`` prints it; ``Model(config=...)`` reads such a file."""
    return _kneesim.default_configuration_toml()


def data_folders() -> tuple[str, str]:
    """(data folder with loads/ and meshes/, shared folder with implants/gc6-dm)."""
    return tuple(_kneesim.data_folders())


def activities() -> list[str]:
    """The shipped activities: knee-bend, sit-down, stand-up, rig-squat
    (docs/activities.md)."""
    return list(_kneesim.activity_names())


def activity(name: str) -> LoadSeries:
    """The shipped load cycle of an activity (601 samples; loads/*.csv: a
    reconstruction from published summary values, docs/activities.md). Runs of the
    in-vivo activities get the validation table (``Run.validation``)."""
    return _kneesim.shipped_activity(name)


def load_series(path: PathLike, side: str = "right", force_on: str = "femur",
                body_weight_N: float = 981.0) -> LoadSeries:
    """Reads a load file (README "Load files", docs/model.md section 10).

    side: "right" or "left" (a left knee is mirrored into a right one).
    force_on: "femur" (kneesim's convention, F^B: the force the tibia exerts on the
    femur, compression +Fz) or "tibia" (an instrumented tibial tray's; negated).
    body_weight_N: for %BW and %BWm columns.

    Raises InputError naming the file, line, column and value it rejects.
    """
    return _kneesim.read_load_series(_os.fspath(path), side, force_on, float(body_weight_N))


class Model:
    """An implant and the model's parameters.

    implant: "kneesim-uc-size3|4|5" (the committed parametric family; size 4 by
    default), "generated:SIZE", "gc6" (Grand Challenge 6, from the shared folder) or
    the path of an implant.toml (docs/implant-description.md).
    parameters: {key: value}, keys as in :func:`parameters` (units in their names),
    values as numbers or the text ``--set`` takes; applied after ``config``.
    config: a TOML configuration file (``kneesim parameters`` writes a complete one).

    Raises InputError (``key`` and ``value`` set) for an unknown key or a bad value.
    """

    def __init__(self, implant: str = "kneesim-uc-size4",
                 parameters: Optional[Mapping[str, Any]] = None,
                 config: Optional[PathLike] = None) -> None:
        self._model = _kneesim.Model(implant, dict(parameters or {}),
                                     None if config is None else _os.fspath(config))

    @property
    def implant(self) -> str:
        """The implant as named."""
        return self._model.implant

    @property
    def parameters(self) -> dict[str, str]:
        """Every parameter's value as text, in the unit its key names."""
        return self._model.parameters

    @property
    def configuration_toml(self) -> str:
        """The complete configuration (TOML), as a run writes configuration.toml."""
        return self._model.configuration_toml

    @property
    def inputs(self) -> list[tuple[str, str]]:
        """(role, path) of every file the model read: implant, meshes, configuration."""
        return list(self._model.inputs)

    def run(self, loads: Union[LoadSeries, str], out: Optional[PathLike] = None,
            progress: bool = True, *, resume: bool = False, force: bool = False,
            vtk_every: int = 0, strict: bool = False, check_placement: bool = True,
            checkpoint_every_s: float = 10.0) -> Run:
        """Runs one activity cycle into a results folder, as ``kneesim run`` does.

        loads: a :class:`LoadSeries` (:func:`activity`, :func:`load_series`), or an
        activity's name. out: the results folder (new, empty, or this same run's;
        ``force`` takes any other but /); None: a new temporary folder.
        progress: print the samples' progress to standard error.
        resume: go on from out/checkpoint.bin (then the arrays are read back from
        results.csv). vtk_every: ParaView files of every N-th sample into out/vtk.
        strict: a plausibility warning stops the run (``Run.implausible``).

        The GIL is released while the cycle is solved. A sample that does not
        converge does not raise: ``Run.complete`` is False and ``Run.error`` says why.
        """
        if isinstance(loads, str):
            loads = activity(loads)
        if out is None:
            out = _tempfile.mkdtemp(prefix="kneesim-run-")
        out = _os.fspath(out)
        outcome = self._model.run(loads, out, bool(progress), bool(resume), bool(force), int(vtk_every),
                                  bool(strict), bool(check_placement), float(checkpoint_every_s))
        run = read_results(out) if resume else Run._from_outcome(out, outcome)
        run.wall_time_s = outcome["wall_time_s"]
        run.run_key = outcome["run_key"]
        return run

    def __repr__(self) -> str:
        return f"kneesim.Model(implant={self.implant!r})"
