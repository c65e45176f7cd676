#!/usr/bin/python3
"""Figure 7a as the paper draws it: P(F<=k "unsafe") against k on a log axis, one curve per sigma,
the authors' protocol (left) and dtplan's model of a moving, noisy ball (right).

usage: /usr/bin/python3 scripts/plot_fig7a.py OUT_DIR

Reads OUT_DIR/fig7a_authors.csv and OUT_DIR/fig7a.csv (written by paper_tables) and writes
OUT_DIR/fig7a.png and .svg. The paper's plateaus (0.36, 0.48, 0.51) are dashed on both panels.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_LEVELS = {1.0: 0.36, 2.0: 0.48, 3.0: 0.51}
COLOURS = {1.0: "tab:red", 2.0: "tab:green", 3.0: "tab:blue"}


def read(path, keep):
    curves = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if not keep(row):
                continue
            curves.setdefault(float(row["sigma"]), []).append((float(row["k"]), float(row["p_unsafe"])))
    return curves


def panel(ax, curves, title):
    for sigma, pts in sorted(curves.items()):
        pts.sort()
        c = COLOURS.get(sigma)
        ax.semilogx([p[0] for p in pts], [p[1] for p in pts], "-", color=c, label=f"mu=0, sigma={sigma:g}")
        if sigma in PAPER_LEVELS:
            ax.axhline(PAPER_LEVELS[sigma], color=c, ls="--", lw=1, alpha=0.7, label=f"paper's plateau {PAPER_LEVELS[sigma]:.2f}")
    ax.set_xlabel("steps k (log axis)")
    ax.set_ylabel('P(F<=k "unsafe")')
    ax.set_title(title)
    ax.set_ylim(0, 1)
    ax.set_xlim(1, 1000)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper left")


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[1]
    # the authors' protocol: each arm row's policy, checked at its own sigma
    authors = read(os.path.join(out, "fig7a_authors.csv"),
                   lambda r: r["row"].startswith("authors_arm_") and float(r["mu"]) == 0.0)
    own = read(os.path.join(out, "fig7a.csv"), lambda r: True)
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.2), sharey=True)
    panel(a, authors, "(a) the authors' protocol: static ball in the MDP, noise in the chain")
    panel(b, own, "(b) dtplan's model: the ball moves and is noisy in the MDP")
    fig.suptitle("Figure 7a: probability of reaching an unsafe state within k steps")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, "fig7a." + ext), dpi=110)
    print("written:", os.path.join(out, "fig7a.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
