"""Rotation conventions on NumPy arrays (`kneesim convert` for arrays)."""

from __future__ import annotations

import numpy as np

from . import _kneesim


def convert(values, from_: str = "matrix", to: str = "cardan:ZXY", *, degrees: bool = True,
            unwrap: bool = False, gimbal_lock: str = "error",
            gimbal_tolerance: float = _kneesim.DEFAULT_GIMBAL_LOCK_TOLERANCE,
            orthonormality_tolerance: float = _kneesim.DEFAULT_ORTHONORMALITY_TOLERANCE) -> np.ndarray:
    """Re-expresses rotations R = R_AB (B relative to A) from one convention in
    another, row by row, as ``kneesim convert`` does (README "Kinematic conventions";
    the names: "matrix", "quaternion" (w, x, y, z), "cardan:IJK",
    "cardan-extrinsic:IJK", "euler:IJI", "euler-extrinsic:IJI",
    "projected:femoral|patellar|...", "helical" (angle, axis x, y, z), and the
    aliases "three-cylinder" = "grood-suntay" = "cardan:XYZ").

    values: matrices of shape (N, 3, 3) or (3, 3), or (N, k) / (k,) rows of k values
    (k = 9 row-major for a matrix, 4 for quaternion and helical, 3 for angles).
    Angles in degrees (rad with degrees=False). Returns (N, 3, 3) for "matrix", else
    (N, k); one input row gives one output row without the N axis.

    gimbal_lock: "error" (the command line's rule: a row where `to` is undefined,
    at gimbal lock or with a degenerate projection, raises InputError naming the
    row) or "mark" (such rows are NaN). unwrap: continuous angles along the series
    instead of their principal ranges. Bad matrices (not orthonormal to
    `orthonormality_tolerance`, reflections) raise InputError naming the row.
    """
    a = np.asarray(values, dtype=float)
    k_from = _kneesim.convention_value_count(from_)
    single = a.ndim == 1 or (k_from == 9 and a.ndim == 2 and a.shape == (3, 3))
    if k_from == 9 and a.ndim >= 2 and a.shape[-2:] == (3, 3):
        a = a.reshape(-1, 9)
    elif a.ndim == 1:
        a = a.reshape(1, -1)
    out = _kneesim.convert(np.ascontiguousarray(a), from_, to, degrees, unwrap, gimbal_lock,
                           gimbal_tolerance, orthonormality_tolerance)
    if _kneesim.convention_value_count(to) == 9:
        out = out.reshape(-1, 3, 3)
    return out[0] if single else out
