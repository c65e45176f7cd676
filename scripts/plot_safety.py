#!/usr/bin/python3
"""Figure 7 of the paper, reproduced: P(reaching an unsafe state) against log10(steps) and against sigma.

usage: /usr/bin/python3 scripts/plot_safety.py OUT_DIR

Reads OUT_DIR/fig7a.csv and OUT_DIR/paper_tables.json (written by paper_tables) and writes
OUT_DIR/fig7_safety.png and .svg: (a) P(F<=k "unsafe") against ln k (the paper's axis) for each sigma with the
paper's plateaus dashed; (b) P(F "unsafe") against sigma: the policy planned at each sigma and
checked at each sigma', with the simulated collision frequencies of the Figure 6 arm rows (grid and
iCub agents).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_LEVELS = {1: 0.36, 2: 0.48, 3: 0.51}  # read off the paper's Figure 7a


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[1]
    curves = {}
    with open(os.path.join(out, "fig7a.csv"), newline="") as f:
        for row in csv.DictReader(f):
            curves.setdefault(float(row["sigma"]), []).append((math.log(float(row["k"])), float(row["p_unsafe"])))
    with open(os.path.join(out, "paper_tables.json")) as f:
        tables = json.load(f)

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.8))
    colours = {1.0: "tab:red", 2.0: "tab:green", 3.0: "tab:blue"}
    for sigma, pts in sorted(curves.items()):
        c = colours.get(sigma, None)
        a.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=c, label=f"dtplan, mu=0, sigma={sigma:g}")
        if int(sigma) in PAPER_LEVELS:
            a.axhline(PAPER_LEVELS[int(sigma)], color=c, ls="--", lw=1, alpha=0.7,
                      label=f"paper's plateau, sigma={sigma:g}")
    a.set_xlabel("log(steps k), natural log as in the paper's Figure 7a")
    a.set_ylabel('P(F<=k "unsafe")')
    a.set_title("(a) probability of an unsafe state within k steps")
    a.set_ylim(0, 1)
    a.grid(alpha=0.3)
    a.legend(fontsize=8)

    cross = tables.get("figure7_cross", [])
    planned = sorted({e["planned_sigma"] for e in cross})
    for ps in planned:
        pts = sorted((e["checked_sigma"], e["p_unsafe"]) for e in cross if e["planned_sigma"] == ps)
        b.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=colours.get(ps), label=f"model-checked, planned at sigma={ps:g}")
    own = [(e["checked_sigma"], e["p_unsafe"]) for e in cross if e["planned_sigma"] == e["checked_sigma"]]
    if own:
        b.plot([p[0] for p in own], [p[1] for p in own], "k*", ms=12, label="planned and checked at the same sigma")
    arm_rows = [r for r in tables.get("figure6", []) if r["row"].startswith("fig6_arm")]
    for key, style, colour, what in (("grid", "D--", "tab:purple", "grid agent: the hand point"),
                                     ("icub", "s--", "tab:brown", "iCub agent: the whole arm")):
        pts = [(int(r["row"][-1]), r[key]["collision_rate"]) for r in arm_rows if key in r]
        if pts:
            b.plot([p[0] for p in pts], [p[1] for p in pts], style, color=colour,
                   label=f"simulated collision frequency, {what}")
    b.plot(list(PAPER_LEVELS), list(PAPER_LEVELS.values()), "x:", color="grey", ms=9, label="paper (Figure 7a plateaus)")
    b.set_xlabel("sigma the policy is checked at (trajectory samples; 1 sample = 0.02 m)")
    b.set_ylabel('P(F "unsafe")')
    b.set_title("(b) P(collision) against sigma")
    b.set_xticks([1, 2, 3])
    b.set_ylim(0, 1.02)
    b.grid(alpha=0.3)
    b.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.tight_layout()
    base = os.path.join(out, "fig7_safety")
    fig.savefig(base + ".png", dpi=120)
    fig.savefig(base + ".svg")
    print(f"written {base}.png, {base}.svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
