#!/usr/bin/python3
"""The paper's Figure 7a from Python: P(collision within k steps) of the policy planned for each
noise level sigma = 1, 2, 3, on the human-arm configurations of Figure 6 (dtplan's model of a
moving, noisy ball: the right panel of scripts/plot_fig7a.py, whose fig7a.csv paper_tables
writes with the same values; the authors' protocol of the left panel is not bound in Python).

Per configuration, the whole pipeline of dtplan catch in a few lines: the task from its JSON
configuration, its tables (the Domain Generator), value iteration, the DTMC the policy induces,
and the bounded-reachability query P=? [ F<=k "unsafe" ] for each k.

usage: /usr/bin/python3 python/examples/figure7a.py [OUT.png]

Prints the curve as CSV (k, sigma, p_unsafe); draws OUT.png (default figure7a.png) when
matplotlib is installed (Debian: python3-matplotlib), and says so when it is not.
"""
import pathlib
import sys

import dtplan

CONFIGS = pathlib.Path(__file__).resolve().parents[2] / "examples" / "icub_catch" / "configs"
STEPS = [1, 2, 3, 4, 5, 6, 7, 8, 10, 15, 20, 30, 50, 100, 200, 500, 1000]


def curve(config):
    task = dtplan.Task.from_config(config)
    model = task.materialise()
    solution = dtplan.solve(model, algorithm="vi", epsilon=1e-6)
    chain = dtplan.induce(model, solution, labels=task.labels())
    return [dtplan.check(chain, f'P=? [ F<={k} "unsafe" ]').value for k in STEPS]


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "figure7a.png")
    curves = {}
    print("k,sigma,p_unsafe")
    for sigma in (1, 2, 3):
        curves[sigma] = curve(CONFIGS / f"fig6_arm_s{sigma}.json")
        for k, p in zip(STEPS, curves[sigma]):
            print(f"{k},{sigma},{p!r}")  # round-trip digits
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: python3-matplotlib): no plot drawn", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for sigma, ps in curves.items():
        ax.semilogx(STEPS, ps, marker="o", ms=3, label=f"mu=0, sigma={sigma}")
    ax.set_xlabel("steps k (log axis)")
    ax.set_ylabel('P(F<=k "unsafe")')
    ax.set_title("Figure 7a: probability of a collision within k steps")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
