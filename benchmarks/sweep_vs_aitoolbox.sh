#!/usr/bin/env bash
# One Bellman sweep, dtplan against AI-Toolbox, on the same random MDPs in the same run, alternating:
# AI-Toolbox's ValueIteration (SparseModel, one thread) run for a fixed number of sweeps, and dtplan's
# Jacobi sweep over the double model (bm_sweep) and over its float copy (bm_sweep_compact), on one thread
# (bench_mdp) and on two (bench_mdp_openmp, OMP_NUM_THREADS=2). Prints the time per sweep of each, the
# ratios, and the fraction of the read bandwidth (a dot product over as many bytes, measured in the same
# process) each dtplan sweep reaches.
#
#   bash benchmarks/sweep_vs_aitoolbox.sh
#
# Environment (all optional):
#   BENCH_DIR  build directory of the release-bench preset (default build/bench), with bench_mdp,
#              bench_mdp_openmp and tools/write_random_mdp built
#   ANCHORS    the built peers (default ../shared/anchors: aitoolbox/mdp_bench)
#   WORK       scratch directory for the models' text (default /tmp/dtplan-sweep; 10^6 states: 4.4 GB)
#   SIZES      state counts (default "100000 1000000"; instances of benchmarks/mdp.cpp: 1 and 2)
#   REPS       alternations (default 3; medians quoted)
#   SWEEPS     AI-Toolbox sweeps per run (default 20)
#   OUT        raw outputs (default benchmarks/results/<UTC date>/sweep_vs_aitoolbox)
set -uo pipefail
cd "$(dirname "$0")/.."
BENCH_DIR=${BENCH_DIR:-build/bench}
ANCHORS=$(realpath "${ANCHORS:-../shared/anchors}")
WORK=${WORK:-/tmp/dtplan-sweep}
SIZES=${SIZES:-100000 1000000}
REPS=${REPS:-3}
SWEEPS=${SWEEPS:-20}
OUT=${OUT:-benchmarks/results/$(date -u +%F)/sweep_vs_aitoolbox}
AITB=$ANCHORS/aitoolbox/mdp_bench
for tool in "$BENCH_DIR/benchmarks/bench_mdp" "$BENCH_DIR/benchmarks/bench_mdp_openmp" "$BENCH_DIR/benchmarks/write_random_mdp"; do
  [ -x "$tool" ] || { echo "sweep_vs_aitoolbox: $tool is not built (cmake --preset release-bench; cmake --build build/bench --target bench_mdp bench_mdp_openmp write_random_mdp)" >&2; exit 2; }
done
[ -x "$AITB" ] || { echo "sweep_vs_aitoolbox: skipped: AI-Toolbox's mdp_bench is not at $AITB" >&2; exit 77; }
mkdir -p "$WORK" "$OUT/raw"
load() { cut -d' ' -f1-3 /proc/loadavg; }
{
  echo "date_utc: $(date -u '+%F %T')"
  echo "host: $(hostname); cpu: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), $(nproc) cores"
  echo "git: $(git rev-parse --short HEAD)$(git diff --quiet || echo ' (modified)')"
  echo "load before: $(load)"
} >"$OUT/machine.txt"
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
counter() { # counter JSON BENCHMARK_NAME_PREFIX KEY
  python3 -c 'import json,sys
d = json.load(open(sys.argv[1]))
for b in d["benchmarks"]:
    if b["name"].startswith(sys.argv[2]) and sys.argv[3] in b:
        print(b[sys.argv[3]]); break' "$1" "$2" "$3"
}
printf '%-16s %8s | %10s | %22s %22s | %22s %22s\n' model nnz "AITB ms" "dtplan double 1t (x)" "dtplan float 1t (x)" \
  "dtplan double 2t (x)" "dtplan float 2t (x)" | tee "$OUT/summary.txt"
for n in $SIZES; do
  case $n in 10584) idx=0 ;; 100000) idx=1 ;; 1000000) idx=2 ;; *) echo "no benchmarks/mdp.cpp instance of $n states" >&2; continue ;; esac
  base=$WORK/random_$n
  [ -f "$base.trans" ] || "$BENCH_DIR/benchmarks/write_random_mdp" "$n" "$base" || exit 1
  for rep in $(seq 1 "$REPS"); do
    raw=$OUT/raw/aitoolbox_${n}_$rep.txt
    "$AITB" "$base" 0 "$SWEEPS" >"$raw" 2>&1
    echo "load $(load)" >>"$raw"
    for threads in 1 2; do
      bin=bench_mdp
      [ "$threads" = 2 ] && bin=bench_mdp_openmp
      OMP_NUM_THREADS=$threads DTPLAN_BENCH_LARGE=1 "$BENCH_DIR/benchmarks/$bin" \
        --benchmark_filter="bm_sweep(_compact)?/$idx/" --benchmark_format=json \
        >"$OUT/raw/dtplan_${n}_${threads}t_$rep.json" 2>"$OUT/raw/dtplan_${n}_${threads}t_$rep.err"
    done
  done
  aitb=$(for rep in $(seq 1 "$REPS"); do awk -v k="$SWEEPS" '/^time_s/ { printf "%.4f\n", 1000 * $2 / k }' "$OUT/raw/aitoolbox_${n}_$rep.txt"; done | median)
  aitb_cpu=$(for rep in $(seq 1 "$REPS"); do sed -n 's/.*vi_cpu_s \([^ ]*\).*/\1/p' "$OUT/raw/aitoolbox_${n}_$rep.txt" | awk -v k="$SWEEPS" '{ printf "%.4f\n", 1000 * $1 / k }'; done | median)
  cpu1=$(for rep in $(seq 1 "$REPS"); do counter "$OUT/raw/dtplan_${n}_1t_$rep.json" "bm_sweep/$idx" cpu_time; done | median)
  cpu1f=$(for rep in $(seq 1 "$REPS"); do counter "$OUT/raw/dtplan_${n}_1t_$rep.json" "bm_sweep_compact/$idx" cpu_time; done | median)
  nnz=$(counter "$OUT/raw/dtplan_${n}_1t_1.json" "bm_sweep/$idx" nnz)
  cells=()
  for threads in 1 2; do
    for kind in bm_sweep bm_sweep_compact; do
      ms=$(for rep in $(seq 1 "$REPS"); do counter "$OUT/raw/dtplan_${n}_${threads}t_$rep.json" "$kind/$idx" ms_per_sweep; done | median)
      fr=$(for rep in $(seq 1 "$REPS"); do counter "$OUT/raw/dtplan_${n}_${threads}t_$rep.json" "$kind/$idx" read_fraction; done | median)
      cells+=("$(awk -v a="$aitb" -v d="$ms" -v f="$fr" 'BEGIN { printf "%.2f ms %.2fx bw %2.0f%%", d, a / d, 100 * f }')")
    done
  done
  printf '%-16s %8.3g | %10s | %22s %22s | %22s %22s\n' "random_$n" "$nnz" "$aitb" "${cells[0]}" "${cells[1]}" "${cells[2]}" "${cells[3]}" | tee -a "$OUT/summary.txt"
  awk -v n="random_$n" -v a="$aitb_cpu" -v d="$cpu1" -v f="$cpu1f" 'BEGIN {
    printf "%-16s CPU time per sweep, one thread: AI-Toolbox %.2f ms, dtplan double %.2f ms (%.2fx), float %.2f ms (%.2fx)\n", n, a, d, a / d, f, a / f }' |
    tee -a "$OUT/summary.txt"
done
echo "load after: $(load)" >>"$OUT/machine.txt"
echo "(x: AI-Toolbox ms per sweep / dtplan ms per sweep, wall unless said, medians of $REPS; bw: the sweep's bytes per second over a dot product's read bandwidth on as many threads; raw: $OUT)" | tee -a "$OUT/summary.txt"
