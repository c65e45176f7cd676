#!/usr/bin/env bash
# Issue 18's report from one run: the sweep beside AI-Toolbox (time per sweep, ratio, fraction of the
# read bandwidth on one and two cores: sweep_vs_aitoolbox.sh) and the POMDP table beside SARSOP on every
# shared POMDP file (CPU seconds, bound gap, peak RSS), one after the other on the same machine.
#
#   bash benchmarks/speed_report.sh
#
# The POMDP table: per file, pomdpsol and `dtplan solve --algorithm sarsop` alternate, both to SARSOP's
# default precision 1e-3 with the same CPU-second budget (`--timeout`; dtplan with --cpu-time, as
# pomdpsol counts CPU time). Files SARSOP solves to 1e-3 are run REPS times (CPU s is then the figure);
# the others, where both hit the budget, once (the gap U − L at the budget is the figure). The catch
# task's two static-ball POMDPs (Figure 6) are generated factored (`dtplan generate --factored`) and
# counted with the converged files.
# CPU s: each solver's own solve time (pomdpsol's last table row, dtplan's time_s; parsing excluded by
# both). RSS: /usr/bin/time's maximum resident set size of the whole process.
#
# Environment (all optional):
#   DTPLAN     the dtplan binary (default build/bench/bin/dtplan)
#   BENCH_DIR  the release-bench build for the sweeps (default build/bench)
#   ANCHORS    the built peers (default ../shared/anchors)
#   BENCH_DATA the benchmark files (default ../shared/benchmarks)
#   WORK       scratch (default /tmp/dtplan-report; the sweeps' 10^6-state text model is 4.4 GB)
#   OUT        default benchmarks/results/<UTC date>/speed_report
#   REPS       repetitions of the converged files and of the sweeps (default 3)
#   BUDGET     CPU seconds per POMDP run (default 10)
#   SECTIONS   "sweeps pomdp" (default both)
#   CONVERGED, LIMITED  the POMDP files (relative to BENCH_DATA/pomdp), instead of the shared set
set -uo pipefail
cd "$(dirname "$0")/.."
DTPLAN=$(realpath "${DTPLAN:-build/bench/bin/dtplan}")
BENCH_DIR=${BENCH_DIR:-build/bench}
ANCHORS=$(realpath "${ANCHORS:-../shared/anchors}")
BENCH_DATA=$(realpath "${BENCH_DATA:-../shared/benchmarks}")
WORK=${WORK:-/tmp/dtplan-report}
OUT=${OUT:-benchmarks/results/$(date -u +%F)/speed_report}
REPS=${REPS:-3}
BUDGET=${BUDGET:-10}
SECTIONS=${SECTIONS:-sweeps pomdp}
POMDPSOL=$ANCHORS/sarsop/bin/pomdpsol
[ -x "$DTPLAN" ] || { echo "speed_report: $DTPLAN is not built" >&2; exit 2; }
[ -x "$POMDPSOL" ] || { echo "speed_report: skipped: SARSOP's pomdpsol is not at $POMDPSOL" >&2; exit 77; }
mkdir -p "$WORK" "$OUT/raw"
OUT=$(realpath "$OUT")
load() { cut -d' ' -f1-3 /proc/loadavg; }
{
  echo "date_utc: $(date -u '+%F %T')"
  echo "host: $(hostname); cpu: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), $(nproc) cores"
  echo "git: $(git rev-parse --short HEAD)$(git diff --quiet -- include examples || echo ' (include/ or examples/ modified)')"
  echo "dtplan: $DTPLAN; pomdpsol: $POMDPSOL; budget ${BUDGET} CPU s; reps $REPS"
  echo "load at start: $(load)"
} >"$OUT/machine.txt"

if [[ " $SECTIONS " == *" sweeps "* ]]; then
  echo "== sweeps (load $(load))"
  WORK=$WORK/sweep OUT=$OUT/sweeps REPS=$REPS BENCH_DIR=$BENCH_DIR ANCHORS=$ANCHORS bash benchmarks/sweep_vs_aitoolbox.sh
  echo "load after sweeps: $(load)" >>"$OUT/machine.txt"
fi

[[ " $SECTIONS " == *" pomdp "* ]] || exit 0

# The files SARSOP solves to 1e-3 within a minute (facts/sarsop.md), with the two it refuses as written
# (min_ratio > 1 from 6-digit probabilities) renormalised to full digits, and the rest of the shared set.
converged=${CONVERGED:-"cassandra/1d.POMDP cassandra/4x3.95.POMDP cassandra/cheese.95.POMDP cassandra/parr95.95.POMDP
  cassandra/shuttle.95.POMDP cassandra/tiger.95.POMDP cassandra/tiger.aaai.POMDP
  cassandra/uav-search.raissa-bravo.orig.POMDP pomdpfiles-jl/ejs-ft-counter.POMDP pomdpfiles-jl/marking.POMDP
  pomdpfiles-jl/mcc-example1.POMDP pomdpfiles-jl/mcc-example2.POMDP pomdpfiles-jl/paint.95.POMDP
  pomdpfiles-jl/saci-s100-a10-z31.POMDP pomdpfiles-jl/saci-s12-a6-z5.95.POMDP pomdpfiles-jl/web-mall.POMDP
  rocksample-zmdp/RockSample_4_4.pomdp sarsop-pomdpx/Tiger.pomdpx sarsop/Tiger.pomdp
  variants/1d.noisy.renorm.POMDP variants/4x4.95.renorm.POMDP"}
limited=${LIMITED:-"pomdpfiles-jl/aloha.10.POMDP pomdpfiles-jl/aloha.30.POMDP pomdpfiles-jl/cit.POMDP pomdpfiles-jl/fourth.POMDP
  pomdpfiles-jl/iff.POMDP pomdpfiles-jl/machine.POMDP pomdpfiles-jl/mit.POMDP pomdpfiles-jl/network.POMDP
  pomdpfiles-jl/pentagon.POMDP pomdpfiles-jl/query.s2.POMDP pomdpfiles-jl/query.s4.POMDP pomdpfiles-jl/sunysb.POMDP
  pomdpfiles-jl/tiger-grid.POMDP rocksample-zmdp/RockSample_5_5.pomdp rocksample-zmdp/RockSample_7_8.pomdp
  sarsop-pomdpx/Hallway.pomdpx sarsop-pomdpx/RockSample_7_8.pomdpx sarsop-pomdpx/TagAvoid.pomdpx sarsop/Hallway.pomdp
  sarsop/TagAvoid.pomdp"}
# The catch task's static-ball POMDPs (the paper's Figure 6), written factored as SARSOP loads them.
catch=""
mkdir -p "$WORK/variants" "$WORK/catch"
for config in examples/icub_catch/configs/fig6_pomdp_static.json examples/icub_catch/configs/fig6_pomdp_static_arm.json; do
  name=$(basename "$config" .json)
  "$DTPLAN" generate "$config" "$WORK/catch/$name.pomdpx" --factored --json >"$OUT/raw/catch_$name.generate.json" 2>&1 &&
    catch="$catch catch/$name.pomdpx"
done
sed 's/0\.333333\b/0.3333333333333333/g' "$BENCH_DATA/pomdp/pomdpfiles-jl/1d.noisy.POMDP" >"$WORK/variants/1d.noisy.renorm.POMDP"
sed 's/0\.066667\b/0.0666666666666667/g' "$BENCH_DATA/pomdp/pomdpfiles-jl/4x4.95.POMDP" >"$WORK/variants/4x4.95.renorm.POMDP"

tsv=$OUT/pomdp_runs.tsv
printf 'file\tkind\ttool\trep\tsolve_cpu_s\tmaxrss_kb\tlower\tupper\ttrials\tend\tload1\n' >"$tsv"
run_pair() {  # FILE KIND REP
  local f=$1 kind=$2 r=$3 path name o s l u it st rss
  case $f in variants/* | catch/*) path=$WORK/$f ;; *) path=$BENCH_DATA/pomdp/$f ;; esac
  name=${f//\//_}
  o=$OUT/raw/$name.sarsop.$r
  /usr/bin/time -f '%M' -o "$o.time" "$POMDPSOL" "$path" --precision 1e-3 --timeout "$BUDGET" --output "$WORK/out.policy" >"$o.out" 2>&1
  read -r s l u it <<<"$(awk '/SARSOP finishing/{f=1} f && /^ [0-9]/{t=$1; l=$4; u=$5; n=$2} END{print t, l, u, n}' "$o.out")"
  st=$(grep -q "target precision reached" "$o.out" && echo precision || echo budget)
  rss=$(tail -1 "$o.time")
  printf '%s\t%s\tsarsop\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$f" "$kind" "$r" "$s" "$rss" "$l" "$u" "$it" "$st" "$(cut -d' ' -f1 /proc/loadavg)" >>"$tsv"
  o=$OUT/raw/$name.dtplan.$r
  /usr/bin/time -f '%M' -o "$o.time" "$DTPLAN" solve "$path" --algorithm sarsop --precision 1e-3 --timeout "$BUDGET" --cpu-time --json >"$o.out" 2>&1
  read -r s l u it st <<<"$(python3 -c "import json; j=json.load(open('$o.out')); print(j['time_s'], repr(j['lower']), repr(j['upper']), j['iterations'], 'precision' if j['status'] == 'gap_reached' else 'budget')" 2>/dev/null || echo "nan nan nan nan fail")"
  rss=$(tail -1 "$o.time")
  printf '%s\t%s\tdtplan\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$f" "$kind" "$r" "$s" "$rss" "$l" "$u" "$it" "$st" "$(cut -d' ' -f1 /proc/loadavg)" >>"$tsv"
}
echo "== POMDP table (load $(load))"
for r in $(seq 1 "$REPS"); do for f in $converged $catch; do run_pair "$f" converged "$r"; done; done
for f in $limited; do run_pair "$f" limited 1; done
echo "load after the POMDP table: $(load)" >>"$OUT/machine.txt"

python3 - "$tsv" >"$OUT/pomdp_table.md" <<'EOF'
import csv, statistics, sys
from collections import defaultdict
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
cell = defaultdict(list)
for r in rows: cell[(r["file"], r["tool"])].append(r)
def med(rs, k):
    xs = [float(r[k]) for r in rs if r[k] not in ("", "nan")]
    return statistics.median(xs) if xs else float("nan")
def gap(rs):
    return med(rs, "upper") - med(rs, "lower")
print("| file | SARSOP CPU s | dtplan CPU s | CPU ratio | SARSOP gap | dtplan gap | SARSOP RSS MB | dtplan RSS MB | ends (SARSOP / dtplan) |")
print("|---|---|---|---|---|---|---|---|---|")
for f in dict.fromkeys(r["file"] for r in rows):
    s, d = cell[(f, "sarsop")], cell[(f, "dtplan")]
    sc, dc = med(s, "solve_cpu_s"), med(d, "solve_cpu_s")
    ratio = f"{dc / sc:.2f}" if sc > 0 else "SARSOP below 0.01 s"
    print(f"| {f} | {sc:.3g} | {dc:.3g} | {ratio} | {gap(s):.4g} | {gap(d):.4g} | {med(s, 'maxrss_kb') / 1024:.2f} | "
          f"{med(d, 'maxrss_kb') / 1024:.2f} | {s[0]['end']} / {d[0]['end']} |")
print()
print("CPU ratio = dtplan / SARSOP (medians of the reps); gaps U − L at b0 when the run ended; RSS = peak, whole process.")
EOF
cat "$OUT/pomdp_table.md"
