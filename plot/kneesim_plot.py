#!/usr/bin/env python3
"""Figures and a Markdown report of a kneesim results folder or sweep folder.

    python3 kneesim_plot.py DIR        (what `kneesim plot DIR` runs)

DIR is either
  - a run's results folder (results.csv + summary.json, written by `kneesim run`):
    tibial moments (with the load file's measured moments when it had them), the
    medial, lateral and patello-femoral contact forces, the tibio-femoral and the
    patello-femoral kinematics, all against knee flexion, the downward movement
    (up to summary.json's deepest sample) solid and the upward one dashed; or
  - a sweep folder (summary.csv + cases/, written by `kneesim sweep`): the peak
    patellar flexion, spin, tilt and shift and the peak patello-femoral force
    against the first swept parameter (patella height when it is swept), one series
    per value of the others (the patellar tendon stiffness).
It writes DIR/figures/NAME.png and NAME.svg and DIR/report.md. The SVG files are
deterministic (fixed hash salt, no date): the same input gives the same bytes.

Only matplotlib (Agg backend), numpy and the standard library are used. Exit codes:
0 written, 2 bad input (the message names the folder or file), 3 matplotlib or
numpy missing.
"""

import csv
import json
import math
import os
import sys
import textwrap

EXIT_BAD_INPUT = 2
EXIT_MISSING_MODULE = 3

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    import matplotlib.transforms as mtransforms

    IMPORT_ERROR = None
except ImportError as error:  # reported by main(), so that the CLI can say what to install
    IMPORT_ERROR = error

if IMPORT_ERROR is None:
    matplotlib.rcParams.update({
        "svg.hashsalt": "kneesim",  # element ids from a fixed salt: byte-identical SVGs
        "svg.fonttype": "none",     # text stays text: labels are searchable in the SVG
        "font.size": 9,
        "axes.grid": True,
        "grid.alpha": 0.3,
    })

HERE = os.path.dirname(os.path.abspath(__file__))

FLEXION_LABEL = "knee flexion (deg)"
PATELLA_CONVENTION = (
    "Patellar angles: intrinsic Cardan sequence x, floating y, patellar z of R_FP (kneesim cardan:XYZ, "
    "the Grood & Suntay three-cylinder chain) relative to the first sample: flexion about the femoral "
    "flexion axis (negative when the patella flexes less than the femur), spin + proximal tip lateral, "
    "tilt + toward medial; shift = patella centre along the femoral flexion axis, lateral +. Right knee.")
TIBIOFEMORAL_CONVENTION = (
    "Femoral AP translation = insert y translation (posterior femoral movement +); tibial rotation = "
    "-psi (psi: femoral rotation, Grood & Suntay R_GF = Rz(psi) Ry(phi) Rx(theta)); varus-valgus = phi; "
    "lowest points: AP (y in T) position of each condyle's lowest point. Right knee, G/T: x lateral, "
    "y anterior, z proximal.")
MOMENT_CONVENTION = (
    "Tibial moments: moment of the femur-insert contact forces on the femur about O (the insert's origin), "
    "in T (x lateral, y anterior, z proximal), F^B convention (force of the tibia on the femur). "
    "Right knee.")
FORCE_CONVENTION = (
    "Magnitudes of the contact forces: medial and lateral femur-insert compartments (on the insert), "
    "femur-patella (on the patella).")
DOWN_UP = ("Solid: downward movement (to summary.json's deepest sample); dashed: upward movement.")


class BadInput(Exception):
    """Input the script cannot plot; the message names the folder or file."""


# ---------------------------------------------------------------------------------------
# Reading


def read_csv_table(path):
    """Header and rows (lists of strings) of a comma-separated file with one header line."""
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise BadInput(f"{path}: empty (no header line)")
    header = rows[0]
    body = [r for r in rows[1:] if r]
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise BadInput(f"{path}: line {number} has {len(row)} cells, the header has {len(header)}")
    return header, body


def read_results_csv(path):
    """results.csv as {column: float array}; raises BadInput naming the file."""
    header, body = read_csv_table(path)
    if not body:
        raise BadInput(f"{path}: no samples below the header")
    try:
        values = np.array(body, dtype=float)
    except ValueError as error:
        raise BadInput(f"{path}: a cell is not a number ({error})") from None
    columns = {name: values[:, i] for i, name in enumerate(header)}
    for required in ("sample", "flexion_deg"):
        if required not in columns:
            raise BadInput(f"{path}: no column '{required}'")
    return columns


def read_json(path):
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    try:
        with open(path) as f:
            return json.load(f)
    except json.JSONDecodeError as error:
        raise BadInput(f"{path}: not valid JSON ({error})") from None


class Run:
    """A run's results folder: results.csv columns, summary.json, and the down/up split."""

    def __init__(self, folder):
        self.folder = folder
        csv_path = os.path.join(folder, "results.csv")
        json_path = os.path.join(folder, "summary.json")
        for path in (csv_path, json_path):
            if not os.path.isfile(path):
                raise BadInput(f"{path}: missing (a run's results folder has results.csv and summary.json)")
        self.columns = read_results_csv(csv_path)
        self.summary = read_json(json_path)
        self.results = self.summary.get("results", {})
        self.implant = str(self.summary.get("implant", "unknown implant"))
        self.activity = str(self.summary.get("activity", "unknown activity"))
        self.version = str(self.summary.get("kneesim_version", "?"))
        self.samples_total = int(self.summary.get("loads", {}).get("samples", len(self.columns["sample"])))
        self.samples_solved = len(self.columns["sample"])
        # A run killed before its end has no results block: it is incomplete too.
        self.complete = bool(self.summary.get("complete", False)) and "results" in self.summary
        self.error = self.summary.get("error", "")
        self.deepest_index = self._find_deepest()

    def _find_deepest(self):
        flexion = self.columns["flexion_deg"]
        if "deepest_sample" in self.results:
            matches = np.nonzero(self.columns["sample"] == float(self.results["deepest_sample"]))[0]
            if len(matches):
                return int(matches[0])
        return int(np.argmax(flexion))  # the first sample of largest flexion, as kneesim finds it

    def down(self, column):
        return self.columns[column][: self.deepest_index + 1]

    def up(self, column):
        return self.columns[column][self.deepest_index:]

    def status_text(self):
        if self.complete:
            return f"complete ({self.samples_solved}/{self.samples_total} samples)"
        return f"INCOMPLETE ({self.samples_solved}/{self.samples_total} samples solved)"


class Sweep:
    """A sweep folder: summary.csv rows and the swept parameter keys."""

    def __init__(self, folder):
        self.folder = folder
        path = os.path.join(folder, "summary.csv")
        header, body = read_csv_table(path)
        for required in ("case", "key", "status"):
            if required not in header:
                raise BadInput(f"{path}: no column '{required}'")
        self.header = header
        self.rows = [dict(zip(header, row)) for row in body]
        self.parameters = header[header.index("key") + 1: header.index("status")]
        first = self._first_case_summary()
        self.implant = str(first.get("implant", "unknown implant"))
        self.activity = str(first.get("activity", "unknown activity"))
        self.version = str(first.get("kneesim_version", "?"))

    def _first_case_summary(self):
        for row in self.rows:
            path = os.path.join(self.folder, "cases", row["key"], "summary.json")
            if os.path.isfile(path):
                try:
                    with open(path) as f:
                        return json.load(f)
                except json.JSONDecodeError:
                    continue
        return {}

    def count(self, status):
        return sum(1 for row in self.rows if row["status"] == status)

    def status_text(self):
        n = len(self.rows)
        failed = n - self.count("complete")
        text = f"{n} cases: {self.count('complete')} complete"
        if failed:
            text += f", {self.count('incomplete')} INCOMPLETE, {self.count('error')} FAILED"
        return text


# ---------------------------------------------------------------------------------------
# Figure helpers


def caption_text(subject, *notes):
    """The caption: implant, activity, version and status, then the conventions."""
    head = f"kneesim {subject.version} | implant {subject.implant} | activity {subject.activity} | " \
           f"{subject.status_text()}"
    lines = [head]
    for note in notes:
        lines.extend(textwrap.wrap(note, 150))
    return "\n".join(lines)


def new_figure(nrows, ncols, width_in, height_in, title, caption, sharex=True):
    """A figure with a grid of axes, a title and a caption below the axes."""
    caption_lines = caption.count("\n") + 1
    caption_in = 0.16 * caption_lines + 0.15
    fig = Figure(figsize=(width_in, height_in + caption_in))
    axes = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False)
    fig.suptitle(title, fontsize=11)
    fig.text(0.01, 0.01, caption, ha="left", va="bottom", fontsize=7)
    fig.kneesim_series = {}
    fig.kneesim_caption = caption
    return fig, axes


def finish_layout(fig, caption):
    caption_lines = caption.count("\n") + 1
    height = fig.get_figheight()
    caption_in = 0.16 * caption_lines + 0.15
    fig.tight_layout(rect=(0, caption_in / height, 1, 0.96))


def plot_down_up(fig, ax, run, column, label, color, key=None):
    """The column against flexion, solid going down and dashed going up; records the lines
    in fig.kneesim_series[(key, 'down'|'up')]."""
    key = key or column
    down, = ax.plot(run.down("flexion_deg"), run.down(column), color=color, linestyle="-",
                    linewidth=1.3, label=f"{label}, down")
    fig.kneesim_series[(key, "down")] = down
    if run.deepest_index < run.samples_solved - 1:
        up, = ax.plot(run.up("flexion_deg"), run.up(column), color=color, linestyle="--",
                      linewidth=1.3, label=f"{label}, up")
        fig.kneesim_series[(key, "up")] = up


def title_of(run, what):
    suffix = "" if run.complete else "  [INCOMPLETE]"
    return f"{what}: {run.activity} on {run.implant}{suffix}"


# ---------------------------------------------------------------------------------------
# Run figures: each returns the figure; fig.kneesim_series maps (column, 'down'|'up') to its Line2D.


def figure_tibial_moments(run):
    has_measured = all(f"MB_{a}_Nm" in run.columns for a in "xyz")
    notes = [MOMENT_CONVENTION]
    notes.append("Black: measured moments of the load file (MB_*)." if has_measured
                 else "The load file carried no measured moments.")
    notes.append(DOWN_UP)
    caption = caption_text(run, *notes)
    fig, axes = new_figure(3, 1, 7.5, 7.0, title_of(run, "Tibial moments"), caption)
    names = {"x": "about the lateral axis (flexion-extension)", "y": "about the anterior axis (ab-adduction)",
             "z": "about the proximal axis (axial)"}
    for ax, axis in zip(axes[:, 0], "xyz"):
        plot_down_up(fig, ax, run, f"M_{axis}_Nm", "kneesim", "tab:blue")
        if has_measured:
            plot_down_up(fig, ax, run, f"MB_{axis}_Nm", "measured", "black")
        ax.set_ylabel(f"M_{axis} (N m)")
        ax.set_title(f"M_{axis}: {names[axis]}", fontsize=8, loc="left")
        ax.legend(loc="best", fontsize=7)
    axes[-1, 0].set_xlabel(FLEXION_LABEL)
    finish_layout(fig, caption)
    return fig


def figure_contact_forces(run):
    caption = caption_text(run, FORCE_CONVENTION, DOWN_UP)
    fig, axes = new_figure(1, 1, 7.5, 4.5, title_of(run, "Contact forces"), caption)
    ax = axes[0, 0]
    plot_down_up(fig, ax, run, "medial_force_N", "medial tibio-femoral", "tab:blue")
    plot_down_up(fig, ax, run, "lateral_force_N", "lateral tibio-femoral", "tab:orange")
    plot_down_up(fig, ax, run, "pf_force_N", "patello-femoral", "tab:green")
    ax.set_xlabel(FLEXION_LABEL)
    ax.set_ylabel("contact force (N)")
    ax.legend(loc="best", fontsize=7)
    finish_layout(fig, caption)
    return fig


def figure_tibiofemoral_kinematics(run):
    caption = caption_text(run, TIBIOFEMORAL_CONVENTION, DOWN_UP)
    fig, axes = new_figure(2, 2, 9.0, 6.0, title_of(run, "Tibio-femoral kinematics"), caption)
    panels = [
        (axes[0, 0], [("femoral_ap_mm", "femoral AP translation", "tab:blue")], "femoral AP translation (mm)"),
        (axes[0, 1], [("tibial_rotation_deg", "tibial rotation", "tab:blue")], "tibial rotation (deg)"),
        (axes[1, 0], [("varus_valgus_deg", "varus-valgus", "tab:blue")], "varus-valgus (deg)"),
        (axes[1, 1], [("medial_lowest_point_ap_mm", "medial condyle", "tab:blue"),
                      ("lateral_lowest_point_ap_mm", "lateral condyle", "tab:orange")],
         "lowest point AP position (mm)"),
    ]
    for ax, series, ylabel in panels:
        for column, label, color in series:
            plot_down_up(fig, ax, run, column, label, color)
        ax.set_ylabel(ylabel)
        ax.legend(loc="best", fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel(FLEXION_LABEL)
    finish_layout(fig, caption)
    return fig


def figure_patellofemoral_kinematics(run):
    caption = caption_text(run, PATELLA_CONVENTION, DOWN_UP)
    fig, axes = new_figure(2, 2, 9.0, 6.0, title_of(run, "Patello-femoral kinematics"), caption)
    panels = [
        (axes[0, 0], "patella_shift_mm", "patellar shift", "patellar shift (mm)"),
        (axes[0, 1], "patella_flexion_deg", "patellar flexion", "patellar flexion (deg)"),
        (axes[1, 0], "patella_spin_deg", "patellar spin", "patellar spin (deg)"),
        (axes[1, 1], "patella_tilt_deg", "patellar tilt", "patellar tilt (deg)"),
    ]
    for ax, column, label, ylabel in panels:
        plot_down_up(fig, ax, run, column, label, "tab:purple")
        ax.set_ylabel(ylabel)
        ax.legend(loc="best", fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel(FLEXION_LABEL)
    finish_layout(fig, caption)
    return fig


def read_vtk_surface(path):
    """Points (mm, G), triangles and pressure_MPa of one part's .vtp file (python3-vtk9)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    points = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    cells = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    pressure = vtk_to_numpy(poly.GetPointData().GetArray("pressure_MPa")).astype(float)
    return points, cells, pressure


def deepest_vtk_frame(run):
    """(sample, {part: file}) of the written frame nearest the deepest sample, or None."""
    pvd = os.path.join(run.folder, "vtk", "knee.pvd")
    if not os.path.exists(pvd):
        return None
    import xml.etree.ElementTree as ET
    frames = {}
    for d in ET.parse(pvd).getroot().iter("DataSet"):
        name = d.get("file")
        sample = int(name.rsplit("_", 1)[1].split(".")[0])
        frames.setdefault(sample, {})[name.split("_")[0]] = os.path.join(run.folder, "vtk", name)
    if not frames:
        return None
    deepest = int(run.columns["sample"][run.deepest_index])
    sample = min(frames, key=lambda k: abs(k - deepest))
    return sample, frames[sample]


def figure_pressure_maps(run):
    """Insert and patellar-button pressure at the frame nearest the deepest flexion, on the
    run's one pressure range (vtk/pressure_range.json)."""
    sample, files = deepest_vtk_frame(run)
    with open(os.path.join(run.folder, "vtk", "pressure_range.json")) as f:
        p_max = json.load(f)["pressure_MPa"][1]
    at = np.nonzero(run.columns["sample"] == float(sample))[0]
    flexion = float(run.columns["flexion_deg"][at[0]]) if len(at) else float("nan")
    caption = caption_text(run, f"Contact pressure at sample {sample} ({flexion:.1f} deg flexion), from the "
                                f"ParaView files in vtk/; colour range 0-{p_max:.1f} MPa for the whole run. "
                                "Insert seen from above (x lateral, y anterior); button seen along its "
                                "least principal axis.")
    fig, axes = new_figure(1, 2, 9.0, 4.6, title_of(run, "Contact pressure"), caption, sharex=False)
    axes = axes.ravel()
    mappable = None
    for ax, part, title in [(axes[0], "insert", "tibial insert"), (axes[1], "patella", "patellar button")]:
        points, cells, pressure = read_vtk_surface(files[part])
        if part == "insert":
            u, v = points[:, 0], points[:, 1]
            ax.set_xlabel("x, lateral (mm)")
            ax.set_ylabel("y, anterior (mm)")
        else:  # the button's plane: its two largest principal directions
            centred = points - points.mean(axis=0)
            _, _, vt = np.linalg.svd(centred, full_matrices=False)
            u, v = centred @ vt[0], centred @ vt[1]
            ax.set_xlabel("first principal direction (mm)")
            ax.set_ylabel("second principal direction (mm)")
        mappable = ax.tripcolor(u, v, cells, pressure, shading="gouraud", cmap="viridis", vmin=0.0, vmax=p_max)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
    finish_layout(fig, caption)
    fig.colorbar(mappable, ax=list(axes), label="contact pressure (MPa)", shrink=0.85)
    return fig


def has_vtk_frames(run):
    try:
        import vtkmodules.vtkIOXML  # noqa: F401  (python3-vtk9; optional)
    except ImportError:
        return False
    return deepest_vtk_frame(run) is not None and os.path.exists(
        os.path.join(run.folder, "vtk", "pressure_range.json"))


RUN_FIGURES = [
    ("tibial_moments", figure_tibial_moments, "Tibial moments against flexion"),
    ("contact_forces", figure_contact_forces, "Medial, lateral and patello-femoral contact forces"),
    ("tibiofemoral_kinematics", figure_tibiofemoral_kinematics, "Tibio-femoral kinematics"),
    ("patellofemoral_kinematics", figure_patellofemoral_kinematics, "Patellar shift, flexion, spin and tilt"),
]


# ---------------------------------------------------------------------------------------
# Sweep figures: fig.kneesim_series maps (peak column, series label) to its Line2D;
# fig.kneesim_failed lists (peak column, case, status, artist) for every case that did
# not complete.

SWEEP_X = "patella.height_offset_mm"
SWEEP_SERIES = "patellar_tendon.stiffness_N_per_mm"


def sweep_axes_choice(sweep):
    """(x parameter or None, series parameters): patella height against stiffness when both
    are swept, else the first swept parameter against the others."""
    params = list(sweep.parameters)
    if SWEEP_X in params and SWEEP_SERIES in params:
        return SWEEP_X, [SWEEP_SERIES] + [p for p in params if p not in (SWEEP_X, SWEEP_SERIES)]
    if not params:
        return None, []
    return params[0], params[1:]


def parameter_label(key):
    """'patella.height_offset_mm' -> 'patella.height_offset (mm)'."""
    units = {"_N_per_mm": "N/mm", "_mm": "mm", "_deg": "deg", "_N": "N", "_MPa": "MPa",
             "_N_per_mm3": "N/mm^3", "_Nm": "N m"}
    for suffix in sorted(units, key=len, reverse=True):
        if key.endswith(suffix):
            return f"{key[: -len(suffix)]} ({units[suffix]})"
    return key


def to_float(text):
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def sweep_x_values(sweep, x_key):
    """x per row and tick labels (None when numeric). Non-numeric values are categories."""
    if x_key is None:
        return [float(row["case"]) for row in sweep.rows], None
    texts = [row[x_key] for row in sweep.rows]
    numbers = [to_float(t) for t in texts]
    if all(n is not None for n in numbers):
        return numbers, None
    categories = list(dict.fromkeys(texts))
    return [float(categories.index(t)) for t in texts], categories


def sweep_series_label(row, series_keys):
    if not series_keys:
        return "all cases"
    return ", ".join(f"{parameter_label(k)} = {row[k]}" for k in series_keys)


def plot_sweep_peak(fig, ax, sweep, column, x_key, series_keys):
    xs, categories = sweep_x_values(sweep, x_key)
    groups = {}
    for x, row in zip(xs, sweep.rows):
        groups.setdefault(sweep_series_label(row, series_keys), []).append((x, row))
    colors = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    bottom = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
    for i, (label, members) in enumerate(groups.items()):
        members.sort(key=lambda m: m[0])
        color = colors[i % len(colors)]
        done = [(x, to_float(r[column])) for x, r in members if r["status"] == "complete" and to_float(r[column]) is not None]
        line, = ax.plot([d[0] for d in done], [d[1] for d in done], color=color, marker="o",
                        markersize=4, label=label)
        fig.kneesim_series[(column, label)] = line
        for x, row in members:
            if row["status"] == "complete" and to_float(row[column]) is not None:
                continue
            value = to_float(row[column])
            if value is not None:  # incomplete: a peak over the samples it solved
                artist, = ax.plot([x], [value], linestyle="none", marker="o", markersize=8,
                                  markerfacecolor="none", markeredgecolor="red", markeredgewidth=1.5)
            else:  # no result: a cross on the bottom of the axes at its x
                artist, = ax.plot([x], [0.04], transform=bottom, linestyle="none", marker="x",
                                  markersize=8, color="red", markeredgewidth=1.5, clip_on=False)
            fig.kneesim_failed.append((column, row["case"], row["status"], artist))
    if categories is not None:
        ax.set_xticks(range(len(categories)))
        ax.set_xticklabels(categories)


def sweep_legend(fig, ax):
    handles, _ = ax.get_legend_handles_labels()
    mine = [f for f in fig.kneesim_failed if f[3].axes is ax]
    if any(f[3].get_marker() == "o" for f in mine):
        handles.append(Line2D([], [], linestyle="none", marker="o", markerfacecolor="none",
                              markeredgecolor="red", label="incomplete case (peak of the solved samples)"))
    if any(f[3].get_marker() == "x" for f in mine):
        handles.append(Line2D([], [], linestyle="none", marker="x", color="red", label="failed case (no result)"))
    ax.legend(handles=handles, loc="best", fontsize=7)


def sweep_caption(sweep, x_key, series_keys, what):
    x_text = parameter_label(x_key) if x_key else "case number"
    series_text = ", ".join(parameter_label(k) for k in series_keys) or "none"
    notes = [f"{what} against {x_text}; one series per {series_text}. Lines join the complete cases; "
             "red circles: incomplete cases (peak of the samples they solved), red crosses at the bottom: "
             "cases that failed with no result."]
    return notes


def figure_sweep_patella_peaks(sweep):
    x_key, series_keys = sweep_axes_choice(sweep)
    notes = sweep_caption(sweep, x_key, series_keys, "Peak patellar flexion, spin, tilt and shift")
    notes.append("Peak = the signed value of largest magnitude during the downward movement (summary.csv "
                 "peak_patella_*). " + PATELLA_CONVENTION)
    caption = caption_text(sweep, *notes)
    fig, axes = new_figure(2, 2, 9.0, 6.5, f"Patellar peaks: {sweep.activity} on {sweep.implant}", caption)
    fig.kneesim_failed = []
    panels = [
        (axes[0, 0], "peak_patella_flexion_deg", "peak patellar flexion (deg)"),
        (axes[0, 1], "peak_patella_spin_deg", "peak patellar spin (deg)"),
        (axes[1, 0], "peak_patella_tilt_deg", "peak patellar tilt (deg)"),
        (axes[1, 1], "peak_patella_shift_mm", "peak patellar shift (mm)"),
    ]
    for ax, column, ylabel in panels:
        if column not in sweep.header:
            raise BadInput(f"{os.path.join(sweep.folder, 'summary.csv')}: no column '{column}'")
        plot_sweep_peak(fig, ax, sweep, column, x_key, series_keys)
        ax.set_ylabel(ylabel)
    sweep_legend(fig, axes[0, 0])  # the same series and cases in every panel
    for ax in axes[1]:
        ax.set_xlabel(parameter_label(x_key) if x_key else "case")
    finish_layout(fig, caption)
    return fig


def figure_sweep_pf_force(sweep):
    x_key, series_keys = sweep_axes_choice(sweep)
    notes = sweep_caption(sweep, x_key, series_keys, "Peak patello-femoral contact force")
    notes.append("Peak over the whole cycle (summary.csv peak_pf_force_N).")
    caption = caption_text(sweep, *notes)
    fig, axes = new_figure(1, 1, 7.5, 4.5, f"Peak patello-femoral force: {sweep.activity} on {sweep.implant}",
                           caption)
    fig.kneesim_failed = []
    ax = axes[0, 0]
    if "peak_pf_force_N" not in sweep.header:
        raise BadInput(f"{os.path.join(sweep.folder, 'summary.csv')}: no column 'peak_pf_force_N'")
    plot_sweep_peak(fig, ax, sweep, "peak_pf_force_N", x_key, series_keys)
    ax.set_ylabel("peak patello-femoral force (N)")
    ax.set_xlabel(parameter_label(x_key) if x_key else "case")
    sweep_legend(fig, ax)
    finish_layout(fig, caption)
    return fig


SWEEP_FIGURES = [
    ("sweep_patella_peaks", figure_sweep_patella_peaks, "Peak patellar flexion, spin, tilt and shift"),
    ("sweep_pf_force", figure_sweep_pf_force, "Peak patello-femoral force"),
]


# ---------------------------------------------------------------------------------------
# Writing


def save_figure(fig, figures_dir, name):
    """NAME.png and NAME.svg; the SVG without a date, so equal input gives equal bytes."""
    png = os.path.join(figures_dir, name + ".png")
    svg = os.path.join(figures_dir, name + ".svg")
    fig.savefig(png, dpi=150)
    fig.savefig(svg, metadata={"Date": None})
    return png, svg


def write_figures(subject, figures, folder):
    figures_dir = os.path.join(folder, "figures")
    os.makedirs(figures_dir, exist_ok=True)
    written = []
    for name, build, _ in figures:
        fig = build(subject)
        written.extend(save_figure(fig, figures_dir, name))
    return written


def fmt(value, digits=4):
    if value is None:
        return ""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return f"{value:.{digits}g}"


def md_cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


PEAK_NAMES = {
    "pf_force_N": ("peak patello-femoral force", "N"),
    "total_tibial_force_N": ("peak total tibial force (medial + lateral)", "N"),
    "femoral_ap_mm": ("maximum femoral AP translation", "mm"),
    "tibial_rotation_deg": ("maximum tibial rotation", "deg"),
    "patella_flexion_deg": ("peak patellar flexion", "deg"),
    "patella_spin_deg": ("peak patellar spin", "deg"),
    "patella_tilt_deg": ("peak patellar tilt", "deg"),
    "patella_shift_mm": ("peak patellar shift", "mm"),
    "down_patella_flexion_deg": ("peak patellar flexion going down", "deg"),
    "down_patella_spin_deg": ("peak patellar spin going down", "deg"),
    "down_patella_tilt_deg": ("peak patellar tilt going down", "deg"),
    "down_patella_shift_mm": ("peak patellar shift going down", "mm"),
}


def run_report(run, figures):
    lines = [f"# kneesim report: {run.activity} on {run.implant}", ""]
    lines += [f"- kneesim version: {run.version}",
              f"- status: **{run.status_text()}**",
              f"- loads: {run.summary.get('loads', {}).get('source', '?')}"]
    if "wall_time_s" in run.summary:
        lines.append(f"- wall time: {fmt(run.summary['wall_time_s'], 3)} s")
    if run.error:
        lines.append(f"- error: {md_cell(run.error)}")
    if not run.complete:
        lines.append("- **The run is incomplete**: the figures and peaks cover the samples it solved.")
    lines += ["", f"Conventions. {PATELLA_CONVENTION} {TIBIOFEMORAL_CONVENTION}", ""]

    peaks = run.results.get("peaks", {})
    lines += ["## Peaks", "",
              "kneesim's peaks from summary.json: the signed value of largest magnitude.", "",
              "| quantity | kneesim | at flexion (deg) | direction |", "|---|---|---|---|"]
    for key, (name, unit) in PEAK_NAMES.items():
        peak = peaks.get(key)
        if isinstance(peak, dict):
            lines.append(f"| {name} | {fmt(peak['value'])} {unit} | {fmt(peak['flexion_deg'])} | "
                         f"{peak['direction']} |")
    if "medial_share_at_peak_total_force" in peaks:
        lines.append(f"| medial share of the tibial force at its peak | "
                     f"{fmt(100 * peaks['medial_share_at_peak_total_force'])} % | | |")
    lines.append("")

    lines += ["## Against the published values", ""]
    validation = run.summary.get("validation")
    if validation:
        lines += ["The rows kneesim run wrote to summary.json (\"validation\", also validation.md): "
                  "the published model (Sauer et al. 2021, another implant) and in vivo (Kutzner et al. "
                  "2010, Trepczynski et al. 2012). The band column gives the verdict where the sources "
                  "give a band.", "",
                  "| quantity | kneesim | published model | in vivo | band |", "|---|---|---|---|---|"]
        for row in validation:
            verdict = "" if "inside" not in row else ("inside" if row["inside"] else "OUTSIDE")
            cells = [row.get(k, "") for k in ("quantity", "kneesim", "published_model", "in_vivo")] + [verdict]
            lines.append("| " + " | ".join(md_cell(c) for c in cells) + " |")
    else:
        lines.append(f"No validation rows in summary.json: published values exist only for the shipped "
                     f"activities (knee-bend, sit-down, stand-up), not for '{run.activity}', or the run "
                     f"solved no sample.")
    lines.append("")

    lines += ["## Mismatch of the contact force to the load", ""]
    mismatch = run.results.get("mismatch")
    if mismatch:
        lines += ["| statistic | value |", "|---|---|",
                  f"| max \\|F_contact - F^B\\| | {fmt(mismatch.get('max_N'))} N |",
                  f"| mean \\|F_contact - F^B\\| | {fmt(mismatch.get('mean_N'))} N |",
                  f"| samples with the patellar tendon clamped | {run.results.get('clamped_tendon_samples', '')} |",
                  f"| mean Newton iterations per sample | {fmt(run.results.get('mean_newton_iterations'))} |"]
    else:
        lines.append("summary.json has no mismatch statistics (the run did not finish).")
    lines.append("")

    lines += ["## Tibial moments against the measured moments", ""]
    measured = run.results.get("measured_moments")
    if measured:
        lines += ["| moment | RMSE (N m) | correlation |", "|---|---|---|"]
        for axis in ("M_x", "M_y", "M_z"):
            m = measured.get(axis, {})
            lines.append(f"| {axis} | {fmt(m.get('rmse_Nm'))} | {fmt(m.get('correlation'), 3)} |")
    else:
        lines.append("The load file carried no measured moments.")
    lines.append("")

    lines += ["## Figures", ""]
    for name, _, title in figures:
        lines += [f"### {title}", "", f"![{title}](figures/{name}.png)", "",
                  f"Vector version: [figures/{name}.svg](figures/{name}.svg)", ""]
    return "\n".join(lines)


def sweep_report(sweep, figures):
    x_key, series_keys = sweep_axes_choice(sweep)
    lines = [f"# kneesim sweep report: {sweep.activity} on {sweep.implant}", "",
             f"- kneesim version: {sweep.version}",
             f"- status: **{sweep.status_text()}**",
             f"- swept: {', '.join(sweep.parameters) or 'nothing (cases table without parameters)'}",
             "", "Peaks of the patellar angles and shift are taken during the downward movement. "
             + PATELLA_CONVENTION, "", "## Cases", ""]
    columns = ["case"] + sweep.parameters + ["status", "peak_patella_flexion_deg", "peak_patella_spin_deg",
                                             "peak_patella_tilt_deg", "peak_patella_shift_mm", "peak_pf_force_N",
                                             "peak_pf_force_N_at_flexion_deg", "error"]
    columns = [c for c in columns if c in sweep.header]
    lines += ["| " + " | ".join(columns + ["folder"]) + " |", "|" + "---|" * (len(columns) + 1)]
    for row in sweep.rows:
        cells = []
        for c in columns:
            value = row[c]
            number = to_float(value) if c.startswith("peak_") else None
            cells.append(md_cell(fmt(number) if number is not None else value))
        case_dir = os.path.join(sweep.folder, "cases", row["key"])
        cells.append(f"[cases/{row['key']}](cases/{row['key']}/)" if os.path.isdir(case_dir) else "")
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "Each case's own figures and report: `kneesim plot DIR/cases/KEY`.", "",
              "## Figures", ""]
    for name, _, title in figures:
        lines += [f"### {title}", "", f"![{title}](figures/{name}.png)", "",
                  f"Vector version: [figures/{name}.svg](figures/{name}.svg)", ""]
    return "\n".join(lines)


def write_text(path, text):
    temporary = path + ".partial"
    with open(temporary, "w") as f:
        f.write(text)
    os.replace(temporary, path)


def plot_folder(folder):
    """Figures and report of a run or sweep folder; returns the files written."""
    if not os.path.isdir(folder):
        raise BadInput(f"{folder}: no such results folder")
    has_run = any(os.path.exists(os.path.join(folder, f)) for f in ("results.csv", "summary.json"))
    if has_run:
        subject, figures, report = Run(folder), list(RUN_FIGURES), run_report
        # With `kneesim run --vtk` files (and Debian's python3-vtk9): the pressure maps.
        if has_vtk_frames(subject):
            figures.append(("pressure_maps", figure_pressure_maps, "Contact pressure at the deepest flexion"))
    elif os.path.exists(os.path.join(folder, "summary.csv")):
        subject, figures, report = Sweep(folder), SWEEP_FIGURES, sweep_report
    else:
        raise BadInput(f"{os.path.join(folder, 'results.csv')}: missing; {folder} is neither a run's results "
                       "folder (results.csv, summary.json) nor a sweep's (summary.csv, cases/)")
    written = write_figures(subject, figures, folder)
    report_path = os.path.join(folder, "report.md")
    write_text(report_path, report(subject, figures))
    return written + [report_path]


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return EXIT_BAD_INPUT if len(argv) != 2 else 0
    if IMPORT_ERROR is not None:
        # Started by `kneesim plot`, which then tries another interpreter and has the last word.
        if os.environ.get("KNEESIM_PLOT_CALLER") != "kneesim":
            print(f"kneesim plot: error: {sys.executable} cannot import {IMPORT_ERROR.name or IMPORT_ERROR} "
                  "(on Debian: apt-get install python3-matplotlib python3-numpy)", file=sys.stderr)
        return EXIT_MISSING_MODULE
    try:
        written = plot_folder(argv[1])
    except BadInput as error:
        print(f"kneesim plot: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
