#!/usr/bin/env python3
"""Median per (file, tool) of runs_<tag>.tsv: solve CPU s and max RSS MB, as the README's table."""
import csv, statistics, sys
from collections import defaultdict

tag = sys.argv[1] if len(sys.argv) > 1 else "final"
rows = list(csv.DictReader(open(f"runs_{tag}.tsv"), delimiter="\t"))
tools = []
for r in rows:
    if r["tool"] not in tools:
        tools.append(r["tool"])
cell = defaultdict(list)
meta = {}
for r in rows:
    cell[(r["file"], r["tool"])].append(r)
def med(xs):
    xs = [float(x) for x in xs if x not in ("", "nan")]
    return statistics.median(xs) if xs else float("nan")
hdr = ["file"] + [f"{t} CPU s / RSS MB" for t in tools] + [f"{t} gap/status" for t in tools if t != "sarsop"]
print("| " + " | ".join(hdr) + " |")
print("|" + "---|" * len(hdr))
for f in dict.fromkeys(r["file"] for r in rows):
    out = [f.split("/")[-1]]
    for t in tools:
        rs = cell[(f, t)]
        out.append(f"{med(r['solve_cpu_s'] for r in rs):.4g} / {med(r['maxrss_kb'] for r in rs) / 1024:.2f}")
    for t in tools:
        if t == "sarsop":
            continue
        r = cell[(f, t)][0]
        try:
            gap = float(r["upper"]) - float(r["lower"])
        except ValueError:
            gap = float("nan")
        out.append(f"{gap:.3g} {r['status']} ({r['iterations']} trials)")
    print("| " + " | ".join(out) + " |")
