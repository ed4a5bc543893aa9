"""Reading kneesim's ParaView files (``run(vtk_every=N)``, ``kneesim run --vtk``)
without VTK: VTK XML PolyData with one raw appended block, as output/vtk_polydata.cc
writes them (byte_order of the writing machine, header_type UInt64: each array is its
byte count as a UInt64, then its values)."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import numpy as np

_TYPES = {"Float32": "f4", "Float64": "f8", "UInt8": "u1", "Int32": "i4", "Int64": "i8", "UInt64": "u8"}


def read_vtp(path: "str | os.PathLike[str]") -> dict:
    """One .vtp file of a run as NumPy arrays: ``points`` (n, 3) in mm in G,
    ``triangles`` (m, 3) and ``lines`` (k, 2) as point indices, ``point_data`` and
    ``cell_data`` ({name: array}, units in the names: pressure_MPa, gap_mm,
    force_N (n, 3), area_mm2, permanent_set_mm, tension_N). Only the files kneesim
    writes are supported (appended raw data); others raise ValueError."""
    raw = open(os.fspath(path), "rb").read()
    marker = raw.find(b"<AppendedData")
    start = raw.find(b"_", marker) + 1
    if marker < 0 or start <= 0:
        raise ValueError(f"{path}: no raw <AppendedData> block (not a kneesim .vtp file)")
    # The XML without the binary block, closed again so that it parses.
    root = ET.fromstring(raw[:marker] + b"</VTKFile>")
    order = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    if root.get("header_type") != "UInt64":
        raise ValueError(f"{path}: header_type {root.get('header_type')!r}, expected UInt64")

    def array(element):
        if element.get("format") != "appended":
            raise ValueError(f"{path}: DataArray {element.get('Name')!r} is not appended")
        offset = start + int(element.get("offset"))
        length = int(np.frombuffer(raw, dtype=order + "u8", count=1, offset=offset)[0])
        dtype = np.dtype(order + _TYPES[element.get("type")])
        values = np.frombuffer(raw, dtype=dtype, count=length // dtype.itemsize, offset=offset + 8)
        components = int(element.get("NumberOfComponents", "1"))
        return values.reshape(-1, components) if components > 1 else values.copy()

    piece = root.find("PolyData/Piece")
    out = {"points": array(piece.find("Points/DataArray")).reshape(-1, 3)}
    for name, corners in (("Polys", 3), ("Lines", 2)):
        cells = {a.get("Name"): a for a in piece.findall(f"{name}/DataArray")}
        connectivity = array(cells["connectivity"]) if cells else np.zeros(0, dtype="i4")
        out["triangles" if name == "Polys" else "lines"] = connectivity.reshape(-1, corners)
    out["point_data"] = {a.get("Name"): array(a) for a in piece.findall("PointData/DataArray")}
    out["cell_data"] = {a.get("Name"): array(a) for a in piece.findall("CellData/DataArray")}
    return out
