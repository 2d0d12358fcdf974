"""Line plots of the EVAR study report (scripts/report.py), matplotlib Agg.

Every PNG gets a sidecar <name>.png.json listing, per axes, its title, axis
labels and the lines drawn (label, x and y data) and bars, so a test can
check what a figure shows without reading pixels (tests/report/).
"""
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import report_data as rd  # noqa: E402

COLOURS = plt.rcParams["axes.prop_cycle"].by_key()["color"]


def colour(i):
    return COLOURS[i % len(COLOURS)]


def finite_xy(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    return x[ok], y[ok]


def line(ax, x, y, **kw):
    """Plot only the finite points; nothing (and no legend entry) if there are none."""
    x, y = finite_xy(x, y)
    if len(x) == 0:
        return None
    return ax.plot(x, y, **kw)[0]


MARKERS = ("o", "s", "^", "D", "v", "P", "X")


def style(i):
    """Line width and marker of curve group i: earlier groups wider, so curves that overlap stay visible."""
    return {"lw": max(1.2, 3.4 - 1.1 * i), "marker": MARKERS[i % len(MARKERS)]}


def overlapping(ax):
    """Pairs of labelled curves of an axes on the same x whose y differ by < 1 % of their range of values."""
    lines = [ln for ln in ax.get_lines() if not ln.get_label().startswith("_")]
    pairs = []
    for i, a in enumerate(lines):
        for b in lines[i + 1:]:
            xa, ya, xb, yb = (np.asarray(v, float) for v in (a.get_xdata(), a.get_ydata(), b.get_xdata(), b.get_ydata()))
            if len(xa) and xa.shape == xb.shape and np.allclose(xa, xb):
                scale = max(np.abs(ya).max(), np.abs(yb).max(), 1e-300)
                if np.abs(ya - yb).max() <= 0.01 * scale:
                    pairs.append((a.get_label(), b.get_label()))
    return pairs


def save(fig, path, title):
    axes = []
    overlaps = []
    for ax in fig.axes:
        if ax.get_label() != "<colorbar>":
            overlaps += overlapping(ax)
    groups = []  # connected sets of overlapping curves
    for a, b in overlaps:
        hit = [g for g in groups if a in g or b in g]
        merged = {a, b}.union(*hit) if hit else {a, b}
        groups = [g for g in groups if g not in hit] + [merged]
    if groups:
        title += (". Curves that overlap (within 1 % of their values, so only the last drawn is seen): " +
                  "; ".join("{" + ", ".join(sorted(g)) + "}" for g in groups))
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            continue
        lines = [{"label": ln.get_label(), "x": [float(v) for v in ln.get_xdata()],
                  "y": [float(v) for v in ln.get_ydata()]}
                 for ln in ax.get_lines() if not ln.get_label().startswith("_")]
        bars = [{"label": c.get_label(), "heights": [float(p.get_height()) for p in c.patches]}
                for c in ax.containers]
        axes.append({"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
                     "lines": lines, "bars": bars})
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    with open(path + ".json", "w") as f:
        json.dump({"png": os.path.basename(path), "title": title, "axes": axes, "overlapping": overlaps}, f, indent=1)
    print(f"report: wrote {path}")
    return {"file": os.path.basename(path), "kind": "plot", "title": title}


def pct(values):
    return 100 * np.asarray(values, float)


def legend(ax, **kw):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, **kw)


# ----------------------------------------------------------------------------

def plot_forces(study, data, out):
    cont, direct = data["continuation"], data["direct"]
    n = max([cont["n_limbs"] if cont else 0] + [d["n_limbs"] for d in direct])
    if n == 0:
        return []
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k in range(1, n + 1):
        name = "proximal" if k == 1 else "distal" if k == n else f"limb {k}"
        st = style(k - 1)
        if cont:
            line(ax, pct([f["oversizing"] for f in cont["forces"]]), [f[f"F_{k}"] for f in cont["forces"]],
                 color=colour(k - 1), marker=st["marker"], lw=st["lw"], ms=5, label=f"F_{k} ({name}), continuation")
        if direct:
            line(ax, pct([d["force"]["oversizing"] for d in direct]), [d["force"].get(f"F_{k}", math.nan) for d in direct],
                 color=colour(k - 1), marker=st["marker"], ms=10 - 2 * min(k - 1, 2), mfc="none", mew=1.5, ls=":",
                 label=f"F_{k} ({name}), direct runs")
    ax.set_xlabel("oversizing D_G / D_Ao - 1 (%)")
    ax.set_ylabel("normal fixation force F_k (N)")
    ax.set_title("Fixation force under each stent limb")
    ax.grid(alpha=0.3)
    legend(ax)
    return [save(fig, os.path.join(out, "force_per_limb.png"), "Normal fixation force per stent limb against oversizing "
                 "(continuation: lines; direct runs: open markers)")]


def regions_of(rows):
    regs = []
    for r in rows:
        for c in r:
            if c.endswith("_von_mises_max"):
                name = c[: -len("_von_mises_max")]
                if name not in regs:
                    regs.append(name)
    return regs


def percentile_tag(rows):
    for r in rows:
        for c in r:
            if "_von_mises_p" in c:
                return c.split("_von_mises_")[1]
    return None


def plot_vessel_stress(study, data, out):
    cont, direct = data["continuation"], data["direct"]
    rows = (cont["stress"] if cont else []) + [d["stress"] for d in direct]
    regs = [r for r in regions_of(rows)
            if any(rd.finite(x.get(f"{r}_von_mises_max")) for x in rows)]
    empty = [r for r in regions_of(rows) if r not in regs]
    if empty:
        study.note("vessel_stress.csv: no cells (NaN) in region(s) " + ", ".join(empty) + " (expected for a "
                   "straight tube: no neck, no sac); not plotted")
    if not regs:
        return []
    p = percentile_tag(rows)
    quantities = [("von_mises", "von Mises stress (MPa)", "von Mises Cauchy stress"),
                  ("E", "largest principal strain (1)", "Green-Lagrange strain E of F = F_u F_p (from the MULF stress-free state)"),
                  ("Eu", "largest principal strain (1)", "Green-Lagrange strain of F_u (since the imaged state)")]
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    for ax, (q, ylabel, title) in zip(axes, quantities):
        for i, r in enumerate(regs):
            for j, (stat, ls) in enumerate((("max", "-"), (p, "--"))):
                col = f"{r}_{q}_{stat}"
                st = style(2 * i + j)
                if cont:
                    line(ax, pct([x["oversizing"] for x in cont["stress"]]), [x.get(col, math.nan) for x in cont["stress"]],
                         color=colour(2 * i + j), ls=ls, lw=st["lw"], marker=st["marker"], ms=5,
                         label=f"{r} {stat}, continuation")
                if direct:
                    line(ax, pct([d["stress"].get("oversizing", math.nan) for d in direct]),
                         [d["stress"].get(col, math.nan) for d in direct], color=colour(2 * i + j), ls="none",
                         marker=st["marker"], ms=11 - 2 * min(2 * i + j, 3), mfc="none", mew=1.5,
                         label=f"{r} {stat}, direct")
        ax.set_xlabel("oversizing D_G / D_Ao - 1 (%)")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    legend(axes[0])
    fig.suptitle(f"Landing-zone vessel stress and strain (largest cell value and {p[1:]}th percentile of the cells)",
                 fontsize=11)
    return [save(fig, os.path.join(out, "landing_zone_stress_strain.png"),
                 f"Landing-zone von Mises stress and strain against oversizing (max: solid, {p}: dashed; "
                 "continuation: lines, direct runs: open markers)")]


def plot_diameters(study, data, out):
    prof = data["profiles"]
    if not prof:
        return []
    levels = sorted({r["level"] for r in prof})
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8))
    for ax, body, title in ((axes[0], "stent", "stent rings (one per stent limb)"),
                            (axes[1], "graft", "graft luminal rings (the diameter the stent sits on)")):
        for i, lv in enumerate(levels):
            for source, ls, mk, ms, lw in (("continuation", "-", "o", 5, 2.6), ("direct", "--", "s", 9, 1.3)):
                rows = sorted((r for r in prof if r["body"] == body and r["level"] == lv and r["source"] == source),
                              key=lambda r: r["ring"])
                line(ax, [r["s"] for r in rows], [r["mean_diameter"] for r in rows], color=colour(i), ls=ls, lw=lw,
                     marker=mk, ms=ms, mfc="none" if source == "direct" else None, mew=1.3,
                     label=f"{100 * lv:.4g} %, {source}")
        ax.set_xlabel("arc length s along the deployed SG centreline (mm)")
        ax.set_ylabel("mean diameter (mm)")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3)
    fig.suptitle("Stent-graft diameter along the arc length: continuation against direct runs", fontsize=11)
    return [save(fig, os.path.join(out, "stent_diameter_along_s.png"),
                 "Stent and graft diameter along the arc length, continuation (solid) against direct runs (dashed)")]


def plot_predeformation(study, data, out):
    rows = data["rows"]
    if not rows:
        return []
    files = []
    n = max(len([c for c in r if c.startswith("F_") and c[2:].isdigit()]) for r in rows)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    width = 0.8 / len(rows)
    x = np.arange(n)
    for i, r in enumerate(rows):
        axes[0].bar(x + (i - (len(rows) - 1) / 2) * width, [r.get(f"F_{k}", math.nan) for k in range(1, n + 1)],
                    width, color=colour(i), label=f"predeformation {100 * r['predeformation']:.4g} %")
    axes[0].set_xticks(x, [f"F_{k}" + (" (proximal)" if k == 1 else " (distal)" if k == n else "") for k in range(1, n + 1)])
    axes[0].set_ylabel("normal fixation force (N)")
    axes[0].set_title("Fixation force per limb, end of the run", fontsize=10)
    axes[0].grid(alpha=0.3, axis="y")
    legend(axes[0], loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
    prof = data["profiles"]
    for i, r in enumerate(rows):
        for body, ls, mk in (("stent", "-", "o"), ("graft", "--", ".")):
            pr = sorted((p for p in prof if p["run"] == r["run"] and p["body"] == body), key=lambda p: p["ring"])
            line(axes[1], [p["s"] for p in pr], [p["mean_diameter"] for p in pr], color=colour(i), ls=ls, marker=mk,
                 label=f"{body}, predeformation {100 * r['predeformation']:.4g} %")
    axes[1].set_xlabel("arc length s along the deployed SG centreline (mm)")
    axes[1].set_ylabel("mean diameter (mm)")
    axes[1].set_title("Stent (limb rings) and graft luminal diameter", fontsize=10)
    axes[1].grid(alpha=0.3)
    legend(axes[1], loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    o = study.meta.get("oversizing")
    fig.suptitle(f"With and without stent predeformation at {100 * o:.4g} % oversizing" if o is not None else
                 "With and without stent predeformation", fontsize=11)
    files.append(save(fig, os.path.join(out, "predeformation_forces_diameter.png"),
                      "Fixation forces and SG diameter with and without stent predeformation"))
    return files


def plot_free_sg(study, data, out):
    rows = data["rows"]
    if not rows:
        return []
    fig, ax = plt.subplots(figsize=(7, 4.5))
    line(ax, pct([r["predeformation"] for r in rows]), [r["stent_von_mises_max"] for r in rows], color=colour(3),
         marker="o", label="stent (largest cell value)")
    ax.set_xlabel("degree of predeformation D_Pre / D - 1 (%)")
    ax.set_ylabel("stent von Mises stress (MPa)")
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    line(ax2, pct([r["predeformation"] for r in rows]), [r["graft_von_mises_max"] for r in rows], color=colour(0),
         marker="s", ls="--", label="graft (largest cell value, right axis)")
    ax2.set_ylabel("graft von Mises stress (MPa)")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    if h1 + h2:
        ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
    d = data.get("nominal_diameter")
    ax.set_title(f"Residual stress of the free SG after predeformation (D = {d} mm)" if d else
                 "Residual stress of the free SG after predeformation", fontsize=10)
    return [save(fig, os.path.join(out, "stent_von_mises_vs_predeformation.png"),
                 "Largest residual von Mises stress of stent and graft of the free SG against the degree of predeformation")]


def plot_study(study, data, out):
    if study.name == "oversizing":
        return plot_forces(study, data, out) + plot_vessel_stress(study, data, out) + plot_diameters(study, data, out)
    if study.name == "predeformation":
        return plot_predeformation(study, data, out)
    if study.name == "free_sg":
        return plot_free_sg(study, data, out)
    return []
