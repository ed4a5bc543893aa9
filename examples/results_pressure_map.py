"""A results folder into pandas, and the insert's contact-pressure map from the
ParaView files, read without VTK (kneesim.read_vtp).

    python3 examples/results_pressure_map.py --out /tmp/kb        # runs the knee bend with ParaView files
    python3 examples/results_pressure_map.py --results results/kb # an existing `kneesim run --vtk` folder
"""

import argparse
import glob
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import numpy as np

import kneesim


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", help="an existing results folder with vtk/ (else one is run)")
    parser.add_argument("--out", default="results/pressure-map")
    parser.add_argument("--samples", type=int, default=0, help="only the first N samples of the knee bend")
    args = parser.parse_args(argv)

    folder = args.results
    if folder is None:
        loads = kneesim.activity("knee-bend")
        if args.samples:
            loads = loads.head(args.samples)
        folder = args.out
        kneesim.Model().run(loads, out=folder, vtk_every=10, progress=False)
    df = kneesim.read_results(folder).to_pandas()
    print(df[["flexion_deg", "pf_force_N", "medial_force_N", "lateral_force_N"]].describe().to_string())

    # The frame of deepest flexion among those written (every 10th sample).
    frames = sorted(glob.glob(os.path.join(folder, "vtk", "insert_*.vtp")))
    if not frames:
        raise SystemExit(f"{folder}/vtk has no insert_*.vtp: run with vtk_every (kneesim run --vtk)")
    samples = [int(os.path.basename(f)[len("insert_"):-len(".vtp")]) for f in frames]
    sample = max(samples, key=lambda s: (df["flexion_deg"][s], s))
    insert = kneesim.read_vtp(os.path.join(folder, "vtk", f"insert_{sample:06d}.vtp"))
    pressure = insert["point_data"]["pressure_MPa"]
    p = insert["points"]
    # The articular (upper) face seen from above: the triangles facing up (normal
    # within about 70 deg of +z), not the walls; the base faces down.
    t = insert["triangles"]
    normals = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    up = normals[:, 2] > 0.35 * np.linalg.norm(normals, axis=1)
    triangles = t[up]
    fig, ax = plt.subplots(figsize=(6.5, 4.6), constrained_layout=True)
    shading = ax.tripcolor(mtri.Triangulation(p[:, 0], p[:, 1], triangles), pressure, shading="gouraud",
                           cmap="inferno", vmin=0)
    fig.colorbar(shading, label="contact pressure, MPa")
    ax.set_aspect("equal")
    ax.set_xlabel("x (lateral), mm")
    ax.set_ylabel("y (anterior), mm")
    ax.set_title(f"insert at {df['flexion_deg'][sample]:.1f} deg (sample {sample}), peak {pressure.max():.1f} MPa")
    figure = os.path.join(folder, "insert_pressure.png")
    fig.savefig(figure, dpi=110)
    print("figure:", figure)
    return folder, sample, float(pressure.max()), figure


if __name__ == "__main__":
    main()
