"""Two implants' patello-femoral forces against flexion, going down (solid) and up
(dashed), in the knee bend; by default the committed sizes 3 and 5 of the parametric
ultra-congruent family (`--implants kneesim-uc-size4,gc6` compares with Grand
Challenge 6, which needs the shared folder).

    python3 examples/compare_implants.py --out /tmp/implants
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import kneesim


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results/compare-implants")
    parser.add_argument("--implants", default="kneesim-uc-size3,kneesim-uc-size5")
    parser.add_argument("--samples", type=int, default=0, help="only the first N samples of the knee bend")
    args = parser.parse_args(argv)

    loads = kneesim.activity("knee-bend")
    if args.samples:
        loads = loads.head(args.samples)
    fig, ax = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
    peaks = {}
    for implant in args.implants.split(","):
        run = kneesim.Model(implant=implant).run(loads, out=os.path.join(args.out, implant.replace(":", "-")),
                                                 progress=False)
        flexion, force = run["flexion_deg"], run["pf_force_N"]
        deepest = int(np.argmax(flexion))
        line, = ax.plot(flexion[:deepest + 1], force[:deepest + 1], label=implant)
        ax.plot(flexion[deepest:], force[deepest:], "--", color=line.get_color())
        peaks[implant] = run.summary["results"]["peaks"]["pf_force_N"]
        print(f"{implant}: peak PF force {peaks[implant]['value']:.0f} N at {peaks[implant]['flexion_deg']:.1f} deg")
    ax.set_xlabel("knee flexion, deg")
    ax.set_ylabel("patello-femoral contact force, N")
    ax.set_title("knee bend: down solid, up dashed")
    ax.legend()
    figure = os.path.join(args.out, "pf_force.png")
    fig.savefig(figure, dpi=110)
    print("figure:", figure)
    return peaks, figure


if __name__ == "__main__":
    main()
