"""The published sweep's figure from Python (Sauer et al. 2021, Appl Sci 11:10322):
the peak patellar flexion, spin, tilt and shift of the downward movement and the peak
patello-femoral force against patella height, one series per patellar-tendon
stiffness, on the knee bend.

    python3 examples/published_sweep.py --out /tmp/published            # 3 x 7 cases
    python3 examples/published_sweep.py --samples 40 --heights=-2,2 --stiffnesses 300,1000

A rerun reuses the finished cases (the sweep folder is resumable).
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import kneesim


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="sweeps/published-python")
    parser.add_argument("--stiffnesses", default="300,500,1000", help="patellar tendon, N/mm")
    parser.add_argument("--heights", default="-6:2:6", help="patella height offsets, mm (list or start:step:stop)")
    parser.add_argument("--samples", type=int, default=0, help="only the first N samples of the knee bend")
    parser.add_argument("--workers", type=int, default=0)
    args = parser.parse_args(argv)

    loads = kneesim.activity("knee-bend")
    if args.samples:
        loads = loads.head(args.samples)
    sweep = kneesim.sweep(args.out, grid={"patellar_tendon.stiffness_N_per_mm": args.stiffnesses,
                                          "patella.height_offset_mm": args.heights},
                          loads=loads, workers=args.workers)
    df = sweep.to_pandas()
    print(df[["patellar_tendon.stiffness_N_per_mm", "patella.height_offset_mm", "status",
              "peak_pf_force_N"]].to_string(index=False))

    panels = [("peak_patella_flexion_deg", "patellar flexion, deg"), ("peak_patella_spin_deg", "spin, deg"),
              ("peak_patella_tilt_deg", "tilt, deg"), ("peak_patella_shift_mm", "shift, mm"),
              ("peak_pf_force_N", "PF force, N")]
    fig, axes = plt.subplots(1, len(panels), figsize=(17, 3.6), constrained_layout=True)
    for ax, (column, label) in zip(axes, panels):
        for stiffness, group in df.groupby("patellar_tendon.stiffness_N_per_mm"):
            group = group.sort_values("patella.height_offset_mm")
            ax.plot(group["patella.height_offset_mm"], group[column], "o-", label=f"{stiffness:g} N/mm")
        ax.set_xlabel("patella height offset, mm")
        ax.set_title("peak " + label + (" (down)" if "patella" in column else ""), fontsize=10)
    axes[0].legend(title="tendon stiffness", fontsize=8)
    figure = os.path.join(args.out, "published_sweep.png")
    fig.savefig(figure, dpi=110)
    print("figure:", figure)
    return sweep, figure


if __name__ == "__main__":
    main()
