#!/usr/bin/env python3
"""`kneesim run --vtk` read back with VTK's own XML reader (Debian's python3-vtk9).

Runs a short knee bend (the first 81 samples of loads/knee_bend.csv) with a frame every
20 samples and checks, for every frame listed in knee.pvd:
  - each part's file reads, with the arrays the docs name, one tuple per point;
  - the values are plausible: pressures finite and >= 0, contact == (pressure > 0),
    the insert's node pressures within the run's recorded pressure range;
  - the per-vertex contact forces add up to the contact forces of results.csv:
    insert = -(contact_x, contact_y, contact_z), |patella| = pf_force_N (float32
    storage: 7 significant digits, summed over a few thousand vertices);
  - pressure times area adds up consistently: the femur carries the sum of the
    insert's and the patella's (the transfer to a master surface keeps it), and each
    pair's |F| <= (1 + mu) * sum(p a) (the normal part is at most sum(p a), friction at
    most mu times it);
  - the tendon and ligament lines carry the tensions of results.csv;
  - `kneesim plot` draws the pressure maps from them and the report shows them.
usage: vtk_output_test.py KNEESIM_CLI LOADS_CSV WORK_DIR
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

# float32 keeps 2^-24 = 6e-8 of each value; sums of ~10^4 terms of one sign lose at
# most ~1e-4 relative in the worst case (errors of one sign), usually far less.
FLOAT32_SUM_TOLERANCE = 2e-4
MU = 0.05  # contact.friction_coefficient of the default model
PARTS = ["femur", "insert", "patella", "tissues"]
SURFACE_ARRAYS = {"pressure_MPa": 1, "gap_mm": 1, "contact": 1, "force_N": 3, "area_mm2": 1}

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def read_vtp(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path}: VTK reader error {reader.GetErrorCode()}")
    return reader.GetOutput()


def point_array(poly, name):
    array = poly.GetPointData().GetArray(name)
    return None if array is None else vtk_to_numpy(array)


def main():
    cli, loads, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    short = os.path.join(work, "knee-bend-81.csv")
    with open(loads) as src, open(short, "w") as dst:
        data_lines = 0
        for line in src:
            if line.startswith("#") or data_lines <= 81:  # header line + 81 samples
                dst.write(line)
                data_lines += 0 if line.startswith("#") else 1
    out = os.path.join(work, "run")
    subprocess.run([cli, "run", "--quiet", "--loads", short, "--out", out, "--vtk-every", "20"], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "results.csv")) as f:
        rows = {int(r["sample"]): r for r in csv.DictReader(f)}
    check(len(rows) == 81, f"results.csv has {len(rows)} samples, expected 81")

    vtk_dir = os.path.join(out, "vtk")
    pvd = ET.parse(os.path.join(vtk_dir, "knee.pvd")).getroot()
    datasets = pvd.findall("./Collection/DataSet")
    check(len(datasets) == 5 * 4, f"knee.pvd lists {len(datasets)} datasets, expected 5 frames x 4 parts")
    with open(os.path.join(vtk_dir, "pressure_range.json")) as f:
        import json
        pressure_max = json.load(f)["pressure_MPa"][1]
    check(pressure_max > 1.0, f"pressure range up to {pressure_max} MPa: implausibly low for a loaded knee")

    frames = {}
    for d in datasets:
        frames.setdefault(float(d.get("timestep")), {})[PARTS[int(d.get("part"))]] = os.path.join(vtk_dir, d.get("file"))
    point_counts = {}
    for time, files in sorted(frames.items()):
        sample = int(os.path.basename(files["femur"]).split("_")[1].split(".")[0])
        row = rows[sample]
        check(abs(float(row["time_s"]) - time) < 1e-9, f"sample {sample}: pvd time {time} vs results {row['time_s']}")
        polys = {part: read_vtp(files[part]) for part in PARTS}
        sums = {}
        for part in ["femur", "insert", "patella"]:
            poly = polys[part]
            n = poly.GetNumberOfPoints()
            point_counts.setdefault(part, n)
            check(n == point_counts[part] and n > 100, f"{files[part]}: {n} points")
            check(poly.GetNumberOfPolys() > n, f"{files[part]}: {poly.GetNumberOfPolys()} triangles for {n} points")
            arrays = {}
            for name, components in SURFACE_ARRAYS.items():
                a = point_array(poly, name)
                check(a is not None, f"{files[part]}: no array {name}")
                if a is None:
                    continue
                check(a.shape[0] == n and (a.ndim == 1 if components == 1 else a.shape[1] == components),
                      f"{files[part]}: {name} has shape {a.shape} for {n} points")
                arrays[name] = a
            p, area, contact, force = (arrays["pressure_MPa"], arrays["area_mm2"], arrays["contact"],
                                       arrays["force_N"])
            check(bool((p >= 0).all()) and all(math.isfinite(x) for x in p), f"{files[part]}: negative or non-finite pressure")
            check(bool(((p > 0) == (contact == 1)).all()), f"{files[part]}: contact flag disagrees with pressure")
            check(bool((area > 0).all()), f"{files[part]}: a vertex without area")
            if part == "insert":  # node values: within the range the run recorded
                check(float(p.max()) <= pressure_max * (1 + 1e-6),
                      f"{files[part]}: pressure {p.max()} MPa above the recorded range {pressure_max}")
            sums[part] = (force.astype(float).sum(axis=0), float((p.astype(float) * area).sum()))  # N, N

        contact_force = [float(row[f"contact_{c}_N"]) for c in "xyz"]
        f_insert, pa_insert = sums["insert"]
        scale = math.sqrt(sum(c * c for c in contact_force))
        for k in range(3):
            check(abs(f_insert[k] + contact_force[k]) <= FLOAT32_SUM_TOLERANCE * scale,
                  f"sample {sample}: insert force {f_insert[k]:.4f} N vs -contact {-contact_force[k]:.4f} N (axis {k})")
        f_patella, pa_patella = sums["patella"]
        pf = float(row["pf_force_N"])
        check(abs(math.sqrt(sum(f_patella ** 2)) - pf) <= FLOAT32_SUM_TOLERANCE * max(pf, 1.0),
              f"sample {sample}: |patella force| {math.sqrt(sum(f_patella ** 2)):.4f} N vs pf_force_N {pf:.4f}")
        _, pa_femur = sums["femur"]
        check(abs(pa_femur - pa_insert - pa_patella) <= FLOAT32_SUM_TOLERANCE * (pa_insert + pa_patella),
              f"sample {sample}: femur sum(p a) {pa_femur:.3f} N vs insert + patella {pa_insert + pa_patella:.3f} N")
        check(scale <= (1 + MU) * pa_insert * (1 + FLOAT32_SUM_TOLERANCE),
              f"sample {sample}: |tibial contact| {scale:.2f} N > (1 + mu) sum(p a) = {(1 + MU) * pa_insert:.2f} N")
        check(pf <= (1 + MU) * pa_patella * (1 + FLOAT32_SUM_TOLERANCE) + 1e-9,
              f"sample {sample}: pf force {pf:.2f} N > (1 + mu) sum(p a) = {(1 + MU) * pa_patella:.2f} N")
        print(f"sample {sample}: contact {scale:.1f} N, insert sum(p a) {pa_insert:.1f} N; pf {pf:.1f} N, "
              f"patella sum(p a) {pa_patella:.1f} N")

        tissues = polys["tissues"]
        tension = vtk_to_numpy(tissues.GetCellData().GetArray("tension_N")).astype(float)
        code = vtk_to_numpy(tissues.GetCellData().GetArray("tissue"))
        check(tissues.GetNumberOfLines() == len(tension) == len(code), "tissues: one tension per line")
        for c, column in enumerate(["pt_force_N", "quad_force_N", "mcl_force_N", "lcl_force_N"]):
            expected = float(row[column])
            got = float(tension[code == c].sum())
            check(abs(got - expected) <= FLOAT32_SUM_TOLERANCE * max(expected, 1.0),
                  f"sample {sample}: {column} {expected} N vs lines {got} N")

    # `kneesim plot` draws the pressure maps from these files (with python3-vtk9).
    subprocess.run([cli, "plot", out], check=True, stdout=subprocess.DEVNULL)
    maps = os.path.join(out, "figures", "pressure_maps.png")
    check(os.path.exists(maps), f"{maps}: not written")
    if os.path.exists(maps):
        with open(maps, "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", f"{maps}: not a PNG")
    with open(os.path.join(out, "report.md")) as f:
        check("figures/pressure_maps.png" in f.read(), "report.md does not show the pressure maps")

    if failures:
        print(f"{len(failures)} failures")
        return 1
    print(f"OK: {len(frames)} frames checked")
    return 0


if __name__ == "__main__":
    sys.exit(main())
