#!/usr/bin/python3
"""The catch scene seen from above and from the side, from `dtplan catch` / `simulate-task` traces.

usage: /usr/bin/python3 scripts/plot_scene.py TRACES.csv CONFIG.json OUT_BASE [--episodes N]

Draws, in the iCub simulator's world frame (metres; y up, z towards the robot): the workspace
box, the ball's (noisy) trajectory, the hand's path, the human forearm (ball to elbow) at
every other step, the iCub arm (torso base, shoulder, elbow, wrist, hand; from the traces of the
iCub agent) at every third step and the last, for the first N recorded episodes (default 3; the first in full colour).
Writes OUT_BASE.png and OUT_BASE.svg.
"""
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402


def read_traces(path):
    episodes = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            episodes.setdefault(int(row["episode"]), []).append({k: row[k] for k in row})
    return episodes


def num(x):
    return float(x) if x not in ("nan", "inf", "-inf") else float(x.replace("inf", "inf"))


def main(argv):
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    traces, config_path, out = argv[1], argv[2], argv[3]
    n_episodes = int(argv[argv.index("--episodes") + 1]) if "--episodes" in argv else 3
    with open(config_path) as f:
        config = json.load(f)
    ws = config.get("workspace", {})
    lo = ws.get("min", [-0.13, 0.57, 0.22])
    hi = ws.get("max", [0.13, 0.61, 0.48])
    step = ws.get("step", [0.02, 0.02, 0.02])
    episodes = read_traces(traces)
    keys = sorted(episodes)[:n_episodes]

    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    views = [("top view (from above)", 0, 2, "x (m), along the ball's line", "z (m), towards the robot"),
             ("side view", 0, 1, "x (m), along the ball's line", "y (m), up")]
    for ax, (title, i, j, xl, yl) in zip(axes, views):
        ax.add_patch(Rectangle((lo[i] - step[i] / 2, lo[j] - step[j] / 2), hi[i] - lo[i] + step[i],
                               hi[j] - lo[j] + step[j], fill=False, ls="--", color="grey",
                               label="robot workspace (cells)"))
        for n, e in enumerate(keys):
            rows = episodes[e]
            alpha = 1.0 if n == 0 else 0.35
            bx = [num(r["ball_" + "xyz"[i]]) for r in rows]
            by = [num(r["ball_" + "xyz"[j]]) for r in rows]
            hx = [num(r["hand_" + "xyz"[i]]) for r in rows]
            hy = [num(r["hand_" + "xyz"[j]]) for r in rows]
            ax.plot(bx, by, "o-", color="tab:red", alpha=alpha, ms=4, label="ball (noisy trajectory)" if n == 0 else None)
            ax.plot(hx, hy, "s-", color="tab:blue", alpha=alpha, ms=4, label="robot hand" if n == 0 else None)
            if n == 0:
                ax.plot(hx[0], hy[0], "k*", ms=11, label="hand start")
                for k, r in enumerate(rows):
                    ex, ey = num(r["elbow_" + "xyz"[i]]), num(r["elbow_" + "xyz"[j]])
                    last_step = k == len(rows) - 1
                    if math.isnan(ex) or (k % 2 and not last_step):
                        continue
                    ax.plot([bx[k], ex], [by[k], ey], "-", color="tab:olive" if last_step else "tab:green", lw=6,
                            alpha=0.6 if last_step else 0.3, solid_capstyle="butt",
                            label="human forearm at the last step" if last_step
                            else ("human forearm (every 2nd step)" if k == 0 else None))
                arm_points = sum(1 for key in rows[0] if key.startswith("arm") and key.endswith("_x"))
                for k, r in enumerate(rows):
                    last_step = k == len(rows) - 1
                    if not arm_points or (k % 3 and not last_step):
                        continue
                    ax_ = [num(r[f"arm{m}_" + "xyz"[i]]) for m in range(arm_points)]
                    ay_ = [num(r[f"arm{m}_" + "xyz"[j]]) for m in range(arm_points)]
                    ax.plot(ax_, ay_, "o-", color="tab:purple", lw=3 if last_step else 1.5, ms=4,
                            alpha=0.9 if last_step else 0.35,
                            label="iCub arm at the last step (torso base, shoulder, elbow, wrist, hand)" if last_step
                            else ("iCub arm (every 3rd step)" if k == 0 else None))
                last = rows[-1]
                d = num(last["human_distance"])
                outcome = "grasp on" if last["grasp"] == "1" else "open hand"
                ax.annotate(f"end: step {last['step']}, {outcome}" + ("" if math.isinf(d) else f", d_rh = {d:.3f} m"),
                            (hx[-1], hy[-1]), textcoords="offset points", xytext=(5, 8), fontsize=8,
                            bbox=dict(boxstyle="round", fc="white", alpha=0.8))
        ax.set_title(title)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    name = config.get("name", config_path)
    agent = "iCub arm (IK; d_rh: signed distance from the whole arm to the forearm)" if "q0" in episodes[keys[0]][0] \
        else "grid agent (hand point)"
    fig.suptitle(f"{name}: {len(keys)} simulated episode(s), the first in full colour; {agent}")
    fig.tight_layout()
    fig.savefig(out + ".png", dpi=120)
    fig.savefig(out + ".svg")
    print(f"written {out}.png, {out}.svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
