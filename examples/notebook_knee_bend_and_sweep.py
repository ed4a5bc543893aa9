# %% [markdown]
# # kneesim in a notebook: a knee bend and a 4-case sweep
# Each `# %%` cell runs as a Jupyter or VS Code cell; the whole file runs as a script:
#     python3 examples/notebook_knee_bend_and_sweep.py [--samples N] [--out DIR]

# %%
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # headless; in a notebook drop this line
import matplotlib.pyplot as plt

import kneesim

parser = argparse.ArgumentParser()
parser.add_argument("--out", default="results/notebook")
parser.add_argument("--samples", type=int, default=0, help="only the first N samples of the knee bend")
args = parser.parse_args()
loads = kneesim.activity("knee-bend")
if args.samples:
    loads = loads.head(args.samples)

# %% The knee bend on the built-in implant; results as a pandas DataFrame.
run = kneesim.Model().run(loads, out=os.path.join(args.out, "knee-bend"), progress=False)
df = run.to_pandas()
print(run, "peak PF force", run.summary["results"]["peaks"]["pf_force_N"])
for row in run.validation:
    print(row)

# %% A 4-case sweep: tendon stiffness x patella height, on every core.
sweep = kneesim.sweep(os.path.join(args.out, "sweep"), loads=loads,
                      grid={"patellar_tendon.stiffness_N_per_mm": [300, 1000],
                            "patella.height_offset_mm": [-4, 4]})
cases = sweep.to_pandas()
print(cases[["patellar_tendon.stiffness_N_per_mm", "patella.height_offset_mm", "peak_pf_force_N"]])

# %% Plot both.
fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
left.plot(df["flexion_deg"], df["pf_force_N"], label="patello-femoral")
left.plot(df["flexion_deg"], df["medial_force_N"], label="medial")
left.plot(df["flexion_deg"], df["lateral_force_N"], label="lateral")
left.set_xlabel("knee flexion, deg")
left.set_ylabel("contact force, N")
left.legend()
for case in range(len(sweep)):
    r = kneesim.read_results(sweep.case_folder(case))
    a = sweep.cases[case]["assignments"]
    right.plot(r["flexion_deg"], r["patella_tilt_deg"],
               label=f"{a['patellar_tendon.stiffness_N_per_mm']} N/mm, {a['patella.height_offset_mm']} mm")
right.set_xlabel("knee flexion, deg")
right.set_ylabel("patellar tilt, deg")
right.legend(fontsize=8)
figure = os.path.join(args.out, "knee_bend_and_sweep.png")
fig.savefig(figure, dpi=110)
print("figure:", figure)
