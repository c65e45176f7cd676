#!/usr/bin/env bash
# Mixed observability side by side: dtplan's SARSOP-like solver on SARSOP's factored POMDPX files, with its
# vectors per value of the observed variables (default) and over every state (--mixed-observability off),
# beside pomdpsol (which uses mixed observability) on the same file, in the same run, at the same CPU budget.
#
#   bash benchmarks/momdp_vs_sarsop.sh [FILE:BUDGET ...]
#       (default: RockSample_7_8.pomdpx:60 TagAvoid.pomdpx:30 RockSample_11_11.pomdpx:30, SARSOP's budgets in
#        facts/sarsop.md and the issue's 30 s for RockSample_11_11)
#
# Both budgets count process CPU time (pomdpsol's --timeout does; dtplan's --cpu-time), so a loaded machine slows
# both alike; neither counts loading the file, which is reported apart: pomdpsol's own "loading time", dtplan's
# CPU time outside its solve (user + sys − time_s: reading, flattening, the initial bounds' setup).
# Environment: DTPLAN (default build/release/bin/dtplan), ANCHORS (../shared/anchors), DATA
# (../shared/benchmarks/pomdp/sarsop-pomdpx), OUT (benchmarks/results/<UTC date>/momdp).
# Writes under OUT: machine.txt, commands.txt, raw/NAME.{sarsop.txt,sarsop.time,slices.json,slices.time,
# flat.json,flat.time} and summary.tsv (gap at b0, peak RSS and load time of each run).
set -uo pipefail
cd "$(dirname "$0")/.."
DTPLAN=$(realpath "${DTPLAN:-build/release/bin/dtplan}")
ANCHORS=$(realpath "${ANCHORS:-../shared/anchors}")
DATA=$(realpath "${DATA:-../shared/benchmarks/pomdp/sarsop-pomdpx}")
OUT=${OUT:-benchmarks/results/$(date -u +%F)/momdp}
POMDPSOL="$ANCHORS/sarsop/bin/pomdpsol"
[ -x "$DTPLAN" ] || { echo "no dtplan binary at $DTPLAN (set DTPLAN)" >&2; exit 2; }
[ -x "$POMDPSOL" ] || { echo "no pomdpsol at $POMDPSOL (set ANCHORS)" >&2; exit 2; }
mkdir -p "$OUT/raw"
if [ $# -eq 0 ]; then set -- RockSample_7_8.pomdpx:60 TagAvoid.pomdpx:30 RockSample_11_11.pomdpx:30; fi
{
  echo "date: $(date -u '+%F %T UTC')"; echo "host: $(hostname)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
  echo "memory: $(free -g | awk '/Mem:/ {print $2 " GiB"}')"; echo "git: $(git rev-parse --short HEAD)"
  echo "load at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$OUT/machine.txt"
: > "$OUT/commands.txt"
printf 'file\tbudget_cpu_s\tsolver\tlower\tupper\tgap\tmaxrss_mb\tload_s\tvectors\tbeliefs\tslices\n' > "$OUT/summary.tsv"
TIME='%e wall %U user %S sys %M maxrss_kb'
for spec in "$@"; do
  file=${spec%%:*}; budget=${spec##*:}; name=${file%.pomdpx}; raw="$OUT/raw/$name"
  model="$DATA/$file"
  [ -f "$model" ] || { echo "$model not found" >&2; continue; }
  c_sarsop="$POMDPSOL $model --timeout $budget -o /tmp/dtplan-momdp-$name.policy"
  c_slices="$DTPLAN solve $model --cpu-time --timeout $budget --json"
  c_flat="$DTPLAN solve $model --cpu-time --timeout $budget --json --mixed-observability off"
  printf '%s\n%s\n%s\n' "$c_sarsop" "$c_slices" "$c_flat" >> "$OUT/commands.txt"
  /usr/bin/time -f "$TIME" -o "$raw.sarsop.time" $c_sarsop > "$raw.sarsop.txt" 2>&1
  /usr/bin/time -f "$TIME" -o "$raw.slices.time" $c_slices > "$raw.slices.json" 2>/dev/null
  /usr/bin/time -f "$TIME" -o "$raw.flat.time" $c_flat > "$raw.flat.json" 2>/dev/null
  python3 - "$file" "$budget" "$raw" >> "$OUT/summary.tsv" <<'PY'
import json, re, sys
file, budget, raw = sys.argv[1:4]
def stats(path):
    f = open(path).read().splitlines()[-1].split()
    return float(f[2]) + float(f[4]), int(f[6]) / 1024.0
log = open(raw + ".sarsop.txt", errors="replace").read()
rows = re.findall(r"^ ([0-9.]+)\s+\d+\s+\d+\s+(\S+)\s+(\S+)\s+\S+\s+(\d+)\s+(\d+)\s*$", log, re.M)
t, lo, up, alphas, beliefs = rows[-1] if rows else ("nan",) * 5
load = re.search(r"loading time : ([0-9.]+)s", log)
cpu, rss = stats(raw + ".sarsop.time")
print("\t".join([file, budget, "pomdpsol", lo, up, "%.5g" % (float(up) - float(lo)), "%.0f" % rss,
                 load.group(1) if load else "nan", alphas, beliefs, "-"]))
for kind in ("slices", "flat"):
    try:
        d = json.load(open(raw + "." + kind + ".json"))
    except Exception:
        print("\t".join([file, budget, "dtplan-" + kind] + ["nan"] * 8)); continue
    cpu, rss = stats(raw + "." + kind + ".time")
    print("\t".join(str(x) for x in [file, budget, "dtplan-" + kind, d["lower"], d["upper"], "%.5g" % d["gap"],
                                     "%.0f" % rss, "%.2f" % (cpu - d["time_s"]), d["alpha_vectors"], d["beliefs"],
                                     d["slices"]]))
PY
  tail -3 "$OUT/summary.tsv"
done
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"
