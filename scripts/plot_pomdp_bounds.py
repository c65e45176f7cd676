#!/usr/bin/python3
"""The POMDP solver's bounds against time, from the NAME.bounds.csv `dtplan catch` writes.

usage: /usr/bin/python3 scripts/plot_pomdp_bounds.py BOUNDS.csv OUT_BASE [--paper-seconds S]

Plots the lower and upper bounds on the value of the start belief against wall-clock time
(log scale) and, with --paper-seconds, marks the time the paper's APPL run took.
Writes OUT_BASE.png and OUT_BASE.svg.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    rows = []
    with open(argv[1], newline="") as f:
        for r in csv.DictReader(f):
            t, lo, up = float(r["time_s"]), float(r["lower"]), float(r["upper"])
            if math.isfinite(lo) and math.isfinite(up):
                rows.append((max(t, 1e-4), lo, up))
    if not rows:
        print("no finite bounds in " + argv[1], file=sys.stderr)
        return 1
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    t = [r[0] for r in rows]
    ax.step(t, [r[2] for r in rows], where="post", color="tab:red", label="upper bound U(b0)")
    ax.step(t, [r[1] for r in rows], where="post", color="tab:blue", label="lower bound L(b0)")
    ax.fill_between(t, [r[1] for r in rows], [r[2] for r in rows], step="post", color="grey", alpha=0.2, label="gap")
    if "--paper-seconds" in argv:
        s = float(argv[argv.index("--paper-seconds") + 1])
        ax.axvline(s, color="k", ls="--", lw=1)
        ax.annotate(f"paper's APPL run: {s:g} s", (s, rows[-1][1]), textcoords="offset points", xytext=(-150, 10),
                    fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel("wall-clock time (s, log scale)")
    ax.set_ylabel("value of the start belief (discounted reward)")
    ax.set_title(f"SARSOP-like solver on the static-ball POMDP: final gap {rows[-1][2] - rows[-1][1]:.3g}")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(argv[2] + ".png", dpi=120)
    fig.savefig(argv[2] + ".svg")
    print(f"written {argv[2]}.png, {argv[2]}.svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
