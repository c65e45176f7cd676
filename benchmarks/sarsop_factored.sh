#!/usr/bin/env bash
# SARSOP (APPL's pomdpsol) on the catch task's factored POMDPX, beside dtplan on the same file:
# the like-for-like replacement of the paper's "pi Gen. Time" (APPL on the authors' POMDPX).
#
#   bash benchmarks/sarsop_factored.sh [CONFIG.json ...]   (default: every fig6_*.json and authors_*.json)
#
# Per configuration, one run each, in this order:
#   1. dtplan generate CONFIG FILE.pomdpx --factored --json   (the file, its size and composition time)
#   2. pomdpsol FILE.pomdpx --precision $PRECISION --timeout $BUDGET   (SARSOP's own loading time,
#      its CPU-time progress lines and bounds at b0; timed from outside by GNU time)
#   3. dtplan solve FILE.pomdpx --precision $PRECISION --timeout $BUDGET --json   (dtplan's SARSOP-like
#      solver on the same file, read back through its POMDPX reader)
# Environment: DTPLAN (default build/release/bin/dtplan), ANCHORS (default ../shared/anchors),
# WORK (scratch for the model files, default /tmp/dtplan-sarsop-factored: no model file in the repository),
# OUT (default benchmarks/results/<UTC date>/sarsop_factored), PRECISION (default 1e-3), BUDGET (s, default 600).
# Writes under OUT: machine.txt, commands.txt, raw/NAME.{generate.json,pomdpsol.txt,pomdpsol.time,
# dtplan_solve.json,dtplan_solve.time}, and summary.tsv (one row per configuration, a configuration run
# again replaces its row; read by paper_tables).
set -uo pipefail
cd "$(dirname "$0")/.."
DTPLAN=$(realpath "${DTPLAN:-build/release/bin/dtplan}")
ANCHORS=$(realpath "${ANCHORS:-../shared/anchors}")
WORK=${WORK:-/tmp/dtplan-sarsop-factored}
OUT=${OUT:-benchmarks/results/$(date -u +%F)/sarsop_factored}
PRECISION=${PRECISION:-1e-3}
BUDGET=${BUDGET:-600}
POMDPSOL="$ANCHORS/sarsop/bin/pomdpsol"
[ -x "$DTPLAN" ] || { echo "no dtplan binary at $DTPLAN (set DTPLAN)" >&2; exit 2; }
[ -x "$POMDPSOL" ] || { echo "no pomdpsol at $POMDPSOL (set ANCHORS)" >&2; exit 2; }
mkdir -p "$WORK" "$OUT/raw"
if [ $# -eq 0 ]; then set -- examples/icub_catch/configs/fig6_*.json examples/icub_catch/configs/authors_*.json; fi
{
  echo "date: $(date -u '+%F %T UTC')"; echo "host: $(hostname)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
  echo "memory: $(free -g | awk '/Mem:/ {print $2 " GiB"}')"; echo "git: $(git rev-parse --short HEAD)"
  echo "precision: $PRECISION, budget: $BUDGET s"; echo "load at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$OUT/machine.txt"
: > "$OUT/commands.txt"
[ -s "$OUT/summary.tsv" ] || printf 'name\tstates\tbytes\tentries\tgenerate_s\tsarsop_load_s\tsarsop_init_s\tsarsop_time_s\tsarsop_lower\tsarsop_upper\tsarsop_end\tsarsop_cpu_s\tsarsop_maxrss_kb\tdtplan_time_s\tdtplan_lower\tdtplan_upper\tdtplan_status\tdtplan_cpu_s\tload\n' > "$OUT/summary.tsv"
for config in "$@"; do
  name=$(basename "$config" .json)
  file="$WORK/$name.pomdpx"
  raw="$OUT/raw/$name"
  cmd1="$DTPLAN generate $config $file --factored --json"
  cmd2="$POMDPSOL $file --precision $PRECISION --timeout $BUDGET -o $WORK/$name.policy"
  cmd3="$DTPLAN solve $file --precision $PRECISION --timeout $BUDGET --json"
  printf '%s\n%s\n%s\n' "$cmd1" "$cmd2" "$cmd3" >> "$OUT/commands.txt"
  load=$(cut -d' ' -f1 /proc/loadavg)
  grep -v -P "^$name\t" "$OUT/summary.tsv" > "$OUT/summary.tsv.new"; mv "$OUT/summary.tsv.new" "$OUT/summary.tsv"
  $cmd1 > "$raw.generate.json" || { echo "$name: generate failed" >&2; continue; }
  /usr/bin/time -f '%e wall %U user %S sys %M maxrss_kb' -o "$raw.pomdpsol.time" $cmd2 > "$raw.pomdpsol.txt" 2>&1
  /usr/bin/time -f '%e wall %U user %S sys %M maxrss_kb' -o "$raw.dtplan_solve.time" $cmd3 > "$raw.dtplan_solve.json" 2>/dev/null
  python3 - "$name" "$raw" "$load" >> "$OUT/summary.tsv" <<'EOF'
import json, re, sys
name, raw, load = sys.argv[1:4]
g = json.load(open(raw + ".generate.json"))
log = open(raw + ".pomdpsol.txt", errors="replace").read()
def first(pattern, default="nan"):
    m = re.search(pattern, log)
    return m.group(1) if m else default
rows = re.findall(r"^ ([0-9.]+)\s+\d+\s+\d+\s+(\S+)\s+(\S+)\s+\S+\s+\d+\s+\d+\s*$", log, re.M)
t, lo, up = rows[-1] if rows else ("nan", "nan", "nan")
end = "precision" if "target precision reached" in log else "timeout" if "Preset timeout reached" in log else "other"
st = open(raw + ".pomdpsol.time").read().splitlines()[-1].split()
cpu = float(st[2]) + float(st[4])
try:
    d = json.load(open(raw + ".dtplan_solve.json"))
except Exception:
    d = {}
dt = open(raw + ".dtplan_solve.time").read().splitlines()[-1].split()
print("\t".join(str(x) for x in [name, g.get("states"), g.get("bytes"), g.get("entries"), round(g.get("time_s", 0), 3),
      first(r"loading time : ([0-9.]+)s"), first(r"initialization time : ([0-9.]+)s"), t, lo, up, end,
      round(cpu, 2), st[6], d.get("time_s", "nan"), d.get("lower", "nan"), d.get("upper", "nan"), d.get("status", "nan"),
      round(float(dt[2]) + float(dt[4]), 2), load]))
EOF
  tail -1 "$OUT/summary.tsv"
done
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"
