#!/bin/bash
# Usage: DTPLAN_BINS="before=/path/to/dtplan after=/path/to/dtplan" run.sh TAG REPS FILE...
# BUDGET (default 60) is the CPU-second timeout given to both solvers.
# FILE is relative to /work/shared/benchmarks/pomdp or absolute. Per file, REPS rounds of: pomdpsol, then
# each dtplan binary in turn (alternating, so all see the same load), each under /usr/bin/time -v.
# Raw outputs go to raw/TAG/<dir>_<file>.<tool>.<rep>.{out,time}; one row per run to runs_TAG.tsv.
set -u
tag=$1; reps=$2; shift 2
here=$(cd "$(dirname "$0")" && pwd)
B=/work/shared/benchmarks/pomdp
S=/work/shared/anchors/sarsop/bin/pomdpsol
raw=$here/raw/$tag; mkdir -p "$raw"
tsv=$here/runs_$tag.tsv
[ -f "$tsv" ] || printf 'file\ttool\trep\tsolve_cpu_s\tproc_cpu_s\tmaxrss_kb\tlower\tupper\titerations\tstatus\tload1\n' > "$tsv"
for f in "$@"; do
  case $f in /*) path=$f ;; *) path=$B/$f ;; esac
  name=$(basename "$(dirname "$f")")_$(basename "$f")
  for r in $(seq 1 "$reps"); do
    for spec in sarsop=$S $DTPLAN_BINS; do
      tool=${spec%%=*}; bin=${spec#*=}
      o=$raw/$name.$tool.$r
      load=$(cut -d' ' -f1 /proc/loadavg)
      if [ "$tool" = sarsop ]; then
        /usr/bin/time -v -o $o.time $bin $path --precision 1e-3 --timeout ${BUDGET:-60} --output /tmp/h-sarsop/out.policy > $o.out 2>&1
        # SARSOP's own CPU time and bounds: the row after "SARSOP finishing"; #Trial as iterations
        read s l u it <<< "$(awk '/SARSOP finishing/{f=1} f && /^ [0-9]/{t=$1; l=$4; u=$5; it=$2} END{print t, l, u, it}' $o.out)"
        st=$(grep -q "target precision reached" $o.out && echo precision || echo other)
      else
        /usr/bin/time -v -o $o.time $bin solve $path --algorithm sarsop --precision 1e-3 --timeout ${BUDGET:-60} --cpu-time --json > $o.out 2>&1
        read s l u it st <<< "$(python3 -c "import json; j=json.load(open('$o.out')); print(j['time_s'], repr(j['lower']), repr(j['upper']), j['iterations'], j['status'])" 2>/dev/null || echo "nan nan nan nan fail")"
      fi
      cpu=$(awk -F': ' '/User time/{u=$2} /System time/{s=$2} END{printf "%.2f", u+s}' $o.time)
      rss=$(awk -F': ' '/Maximum resident/{print $2}' $o.time)
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$f" "$tool" "$r" "$s" "$cpu" "$rss" "$l" "$u" "$it" "$st" "$load" >> "$tsv"
    done
  done
done
