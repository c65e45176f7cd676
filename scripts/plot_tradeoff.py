#!/usr/bin/python3
"""The reward-risk trade-off of constrained synthesis on the catch task with the human arm.

usage: /usr/bin/python3 scripts/plot_tradeoff.py OUT_DIR

Reads OUT_DIR/tradeoff.csv (written by paper_tables: for each sigma and each bound epsilon, the best
expected reward of a policy with P(F "unsafe") <= epsilon, and that policy's risk as checked by the
verifier) and OUT_DIR/paper_tables.json (the risk of the policy planned by discounted value iteration,
Figure 7; the synthesis maximises the undiscounted reward, whose optimum may take more risk), and
writes OUT_DIR/tradeoff.png and .svg: (a) reward against the bound epsilon; (b) the checked risk
against epsilon, with the diagonal risk = epsilon and the unconstrained policy's risk.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[1]
    curves = {}
    with open(os.path.join(out, "tradeoff.csv"), newline="") as f:
        for row in csv.DictReader(f):
            curves.setdefault(float(row["sigma"]), []).append(
                (float(row["epsilon"]), float(row["reward"]), float(row["risk"]), row["status"]))
    optimal_risk = {}
    tables_path = os.path.join(out, "paper_tables.json")
    if os.path.exists(tables_path):
        with open(tables_path) as f:
            for e in json.load(f).get("figure7_cross", []):
                if e["planned_sigma"] == e["checked_sigma"]:
                    optimal_risk[e["planned_sigma"]] = e["p_unsafe"]

    colours = {1.0: "tab:red", 2.0: "tab:green", 3.0: "tab:blue"}
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.4))
    for sigma, pts in sorted(curves.items()):
        c = colours.get(sigma)
        feasible = [p for p in pts if p[3] != "infeasible"]
        infeasible = [p for p in pts if p[3] == "infeasible"]
        a.plot([p[0] for p in feasible], [p[1] for p in feasible], "o-", color=c, label=f"sigma={sigma:g}")
        b.plot([p[0] for p in feasible], [p[2] for p in feasible], "o-", color=c, label=f"sigma={sigma:g}")
        for p in infeasible:
            b.plot(p[0], 0, "x", color=c, ms=9)
        if infeasible:
            b.plot([], [], "x", color=c, label=f"sigma={sigma:g}: no policy meets epsilon")
        if sigma in optimal_risk:
            b.axhline(optimal_risk[sigma], color=c, ls=":", lw=1,
                      label=f"risk of the planned policy (Figure 7, discounted VI), sigma={sigma:g}")
    eps = sorted({p[0] for pts in curves.values() for p in pts})
    if eps:
        b.plot([0, eps[-1]], [0, eps[-1]], "k--", lw=1, label="risk = epsilon")
    a.set_xlabel("bound epsilon on P(F unsafe)")
    a.set_ylabel("expected total reward from the start (undiscounted)")
    a.set_title("(a) the best reward that meets the bound")
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    b.set_xlabel("bound epsilon on P(F unsafe)")
    b.set_ylabel("P(F unsafe) of the synthesised policy (model-checked)")
    b.set_title("(b) the risk it takes")
    b.set_ylim(bottom=0)
    b.grid(alpha=0.3)
    b.legend(fontsize=8)
    fig.suptitle("Constrained synthesis on the catch task with the human arm (Figure 6 arm rows)")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"tradeoff.{ext}"), dpi=120)
    print(os.path.join(out, "tradeoff.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
