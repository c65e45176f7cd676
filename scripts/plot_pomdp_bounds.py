#!/usr/bin/python3
"""The POMDP solver's bounds on the value of the start belief against time.

usage: /usr/bin/python3 scripts/plot_pomdp_bounds.py OUT_BASE BOUNDS.csv [BOUNDS.csv ...]

Each BOUNDS.csv (columns time_s, trials, lower, upper: one row per trial of the SARSOP-like
solver, as `paper_tables` and `dtplan catch` write them) becomes one panel: the lower bound
L(b0) and the upper bound U(b0) against wall-clock time (log scale), the gap shaded, and the
number of trials on the right axis (time on a log scale when it spans more than 20x). Writes OUT_BASE.png and OUT_BASE.svg.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TITLES = {
    "fig6_pomdp_static": "static-ball catch POMDP (404 states, 404 observations)",
    "tiger": "Tiger (2 states)",
}


def read(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            t, k, lo, up = float(r["time_s"]), int(r["trials"]), float(r["lower"]), float(r["upper"])
            if math.isfinite(lo) and math.isfinite(up):
                rows.append((t, k, lo, up))
    return rows


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, files = argv[1], argv[2:]
    data = [(f, read(f)) for f in files]
    data = [(f, rows) for f, rows in data if rows]
    if not data:
        print("no finite bounds in " + ", ".join(files), file=sys.stderr)
        return 1
    fig, axes = plt.subplots(1, len(data), figsize=(6.4 * len(data), 4.6), squeeze=False)
    for ax, (path, rows) in zip(axes[0], data):
        t0 = min(r[0] for r in rows if r[0] > 0) if any(r[0] > 0 for r in rows) else 1e-6
        floor = t0 / 2  # the first report (initial bounds) can be at t = 0: put it at half the next time
        t = [max(r[0], floor) for r in rows]
        lo = [r[2] for r in rows]
        up = [r[3] for r in rows]
        ax.step(t, up, where="post", color="tab:red", label="upper bound U(b0)")
        ax.step(t, lo, where="post", color="tab:blue", label="lower bound L(b0)")
        ax.fill_between(t, lo, up, step="post", color="grey", alpha=0.2, label="gap U - L")
        if t[-1] / t[0] >= 20:
            ax.set_xscale("log")
            ax.set_xlabel("wall-clock time since the solver started (s, log scale)")
        else:  # less than a decade and a bit (the initial bounds took most of the run): linear
            ax.set_xlabel("wall-clock time since the solver started (s)")
            ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 2))
        ax.set_ylabel("value of the start belief b0 (expected discounted reward)")
        stem = os.path.basename(path).replace(".bounds.csv", "")
        gap = up[-1] - lo[-1]
        ax.set_title(f"{TITLES.get(stem, stem)}\n{rows[-1][1]} trials, {rows[-1][0]:.3g} s: "
                     f"L = {lo[-1]:.5g}, U = {up[-1]:.5g}, gap {gap:.2g}", fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(loc="lower right", fontsize=9)
        # The trial count on a secondary axis: trials against the same time axis.
        top = ax.twinx()
        top.plot(t, [r[1] for r in rows], ":", color="tab:green", lw=1.2, label="trials (right axis)")
        top.set_ylabel("trials done", color="tab:green")
        top.tick_params(axis="y", colors="tab:green")
        top.legend(loc="center right", fontsize=9)
    fig.suptitle("SARSOP-like point-based solver: bounds on V*(b0) against time, as it ran")
    fig.tight_layout()
    fig.savefig(out + ".png", dpi=120)
    fig.savefig(out + ".svg")
    print(f"written {out}.png, {out}.svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
