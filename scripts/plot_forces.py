#!/usr/bin/python3
"""Fixation forces of one run against oversizing (its continuation stage).

    /usr/bin/python3 scripts/plot_forces.py <output directory> [out.png]

Reads <output directory>/results.csv (one row per converged step) and draws
F_prox and F_dist (METHOD section 6) of the deployed state and of every
continuation step against the oversizing D_G / D_Ao - 1; default out.png:
<output directory>/forces.png. Needs Debian's python3-matplotlib.
"""
import csv
import os
import sys


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out_dir = sys.argv[1]
    png = sys.argv[2] if len(sys.argv) > 2 else os.path.join(out_dir, "forces.png")
    with open(os.path.join(out_dir, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    # The deployed state (the last row before the continuation) and every
    # continuation step.
    first = next((i for i, r in enumerate(rows) if r["stage"] == "continuation"), None)
    if first is None or first == 0:
        sys.exit("plot_forces: no continuation stage in " + out_dir + "/results.csv")
    points = [rows[first - 1]] + [r for r in rows[first:] if r["stage"] == "continuation"]
    x = [100. * float(r["oversizing"]) for r in points]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 3.6), dpi=110)
    ax.plot(x, [float(r["F_prox"]) for r in points], "o-", ms=3, label="F_prox (proximal limb)")
    ax.plot(x, [float(r["F_dist"]) for r in points], "s--", ms=3, label="F_dist (distal limb)")
    ax.set_xlabel("oversizing D_G / D_Ao - 1 (%)")
    ax.set_ylabel("normal fixation force (N)")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(os.path.basename(os.path.normpath(out_dir)) + ": deployment, then continuation", fontsize=9)
    fig.tight_layout()
    fig.savefig(png)
    print("plot_forces: wrote " + png)


if __name__ == "__main__":
    main()
