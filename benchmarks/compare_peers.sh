#!/usr/bin/env bash
# Runs each peer tool beside dtplan on the same file, in the same run, alternating (peer, dtplan,
# peer, dtplan, ...), prints both, and keeps every raw output: the README's "Figures measured"
# ratios against AI-Toolbox, PRISM and SARSOP come from what this script writes.
#
#   bash benchmarks/compare_peers.sh [SECTION ...]      SECTION: vi dtmc sarsop static parse (default: all)
#
# Environment (all optional):
#   DTPLAN        the dtplan binary (default build/release/bin/dtplan)
#   ANCHORS       the built peers (default ../shared/anchors: aitoolbox/mdp_bench, prism/bin/prism,
#                 sarsop/bin/pomdpsol; see its README)
#   BENCH_DATA    the benchmark files (default ../shared/benchmarks)
#   WORK          scratch directory for decompressed and converted models (default /tmp/dtplan-compare);
#                 no model file is written into the repository
#   OUT           where the raw outputs go (default benchmarks/results/<UTC date>/compare_peers)
#   REPS          timed repetitions of each command (default 3; the median is quoted)
#   EPSILON       value iteration's guaranteed error (default 1e-6)
#   PRECISION     SARSOP's and dtplan's target gap at the start belief (default 1e-3)
#
# Timing: every run is timed from outside by GNU time (/usr/bin/time: wall, user and system seconds
# of the process and of the children it waited for, such as a decompression child; peak RSS), and
# each tool's own figures (solve time, sweeps, bound) are read from its output. Writes, under OUT:
#   machine.txt   date, host, CPU, cores, memory, load before and after each section, git revision
#   commands.txt  every command line run, in order
#   runs.tsv      section case tool rep wall_s user_s sys_s cpu_s maxrss_kb exit  (one row per run)
#   metrics.tsv   section case tool rep key value (figures read from each run's output)
#   raw/          each run's stdout and stderr
#   summary.txt   what this script prints: medians, side by side, and the ratios (appended per run;
#                 a section run again replaces its rows in runs.tsv, metrics.tsv and raw/)
set -uo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
DTPLAN=$(realpath "${DTPLAN:-build/release/bin/dtplan}")
ANCHORS=$(realpath "${ANCHORS:-../shared/anchors}")
BENCH_DATA=$(realpath "${BENCH_DATA:-../shared/benchmarks}")
WORK=${WORK:-/tmp/dtplan-compare}
OUT=${OUT:-benchmarks/results/$(date -u +%F)/compare_peers}
REPS=${REPS:-3}
EPSILON=${EPSILON:-1e-6}
PRECISION=${PRECISION:-1e-3}
sections=("$@")
[ ${#sections[@]} -eq 0 ] && sections=(vi dtmc sarsop static parse)

AITB=$ANCHORS/aitoolbox/mdp_bench
PRISM=$ANCHORS/prism/bin/prism
POMDPSOL=$ANCHORS/sarsop/bin/pomdpsol
for tool in "$DTPLAN" /usr/bin/time; do
  [ -x "$tool" ] || { echo "missing: $tool" >&2; exit 2; }
done
mkdir -p "$WORK" "$OUT/raw"
OUT=$(realpath "$OUT")
summary=$OUT/summary.txt
echo "### run of $(date -u '+%F %T') UTC: ${sections[*]}" >>"$summary"
[ -f "$OUT/runs.tsv" ] || printf 'section\tcase\ttool\trep\twall_s\tuser_s\tsys_s\tcpu_s\tmaxrss_kb\texit\n' >"$OUT/runs.tsv"
[ -f "$OUT/metrics.tsv" ] || printf 'section\tcase\ttool\trep\tkey\tvalue\n' >"$OUT/metrics.tsv"

# A section run again replaces its earlier rows.
reset_section() {
  local f
  for f in "$OUT/runs.tsv" "$OUT/metrics.tsv"; do
    awk -F'\t' -v s="$1" 'NR == 1 || $1 != s' "$f" >"$f.new" && mv "$f.new" "$f"
  done
  rm -f "$OUT/raw/$1__"*
}
say() { printf '%s\n' "$*" | tee -a "$summary"; }
load() { cut -d' ' -f1-3 /proc/loadavg; }

{
  echo "date_utc: $(date -u '+%F %T')"
  echo "host: $(uname -n) $(uname -srm)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
  echo "memory: $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
  echo "git: $(git -C "$repo" rev-parse --short HEAD); modified in the working tree under include/ examples/: $(git -C "$repo" status --porcelain -- include examples | awk '{print $2}' | tr "\n" " ")"
  echo "dtplan: $DTPLAN ($("$DTPLAN" --version 2>&1 | head -1))"
  echo "reps: $REPS  epsilon: $EPSILON  precision: $PRECISION"
  echo "sections: ${sections[*]}"
  echo "load_at_start: $(load)"
} >>"$OUT/machine.txt"

# run SECTION CASE TOOL REP CMD...: one timed run; its output goes to raw/, its times to runs.tsv.
run() {
  local section=$1 case=$2 tool=$3 rep=$4
  shift 4
  local raw=$OUT/raw/${section}__${case}__${tool}__${rep}.txt tf=$WORK/time.$$
  printf '%s\t%s\t%s\t%s\t%s\n' "$section" "$case" "$tool" "$rep" "$*" >>"$OUT/commands.txt"
  /usr/bin/time -f '%e %U %S %M %x' -o "$tf" "$@" >"$raw" 2>&1
  read -r wall user sys rss rc <"$tf"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$section" "$case" "$tool" "$rep" "$wall" "$user" "$sys" \
    "$(awk -v u="$user" -v s="$sys" 'BEGIN {printf "%.2f", u + s}')" "$rss" "$rc" >>"$OUT/runs.tsv"
  echo "# time: wall ${wall} s, user ${user} s, sys ${sys} s, max RSS ${rss} KB, exit ${rc}" >>"$raw"
  LAST_RAW=$raw
}
metric() { printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "$6" >>"$OUT/metrics.tsv"; }
json() { sed -n "s/^ *\"$2\": \"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$1" | head -1; }
# median of a column of runs.tsv (COL) or of a key of metrics.tsv, over the reps of SECTION CASE TOOL
med() {
  awk -F'\t' -v s="$1" -v c="$2" -v t="$3" -v k="$4" '
    FILENAME ~ /runs.tsv$/ && FNR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    FILENAME ~ /runs.tsv$/ && $1 == s && $2 == c && $3 == t && (k in col) { v[n++] = $(col[k]) }
    FILENAME ~ /metrics.tsv$/ && $1 == s && $2 == c && $3 == t && $5 == k { v[n++] = $6 }
    END {
      if (n == 0) { print "-"; exit }
      for (i = 0; i < n; ++i) for (j = i + 1; j < n; ++j) if (v[j] + 0 < v[i] + 0) { x = v[i]; v[i] = v[j]; v[j] = x }
      print (n % 2 ? v[(n - 1) / 2] : (v[n / 2 - 1] + v[n / 2]) / 2)
    }' "$OUT/runs.tsv" "$OUT/metrics.tsv"
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "-" || b == "-" || a + 0 == 0 || b + 0 == 0) print "- (below resolution)"; else printf "%.3g", a / b }'; }

# ---------------------------------------------------------------------------------------------------
# Value iteration: AI-Toolbox's ValueIteration (SparseModel) vs dtplan solve --algorithm vi, on the
# same MDP (the .meta/.trans/.rew text of BENCH_DATA/mdp, gunzipped; for dtplan converted to a
# Cassandra .mdp with the same numbers, digit for digit).
section_vi() {
  say "== value iteration: AI-Toolbox vs dtplan, guaranteed |V - V*| <= $EPSILON   (load $(load))"
  echo "load_before_vi: $(load)" >>"$OUT/machine.txt"
  for base in random_N10584_A16_K8 gridrand_84x126_seed777; do
    local b=$WORK/$base
    if [ ! -f "$b.mdp" ]; then
      cp "$BENCH_DATA/mdp/$base.meta" "$b.meta"
      gunzip -c "$BENCH_DATA/mdp/$base.trans.gz" >"$b.trans"
      gunzip -c "$BENCH_DATA/mdp/$base.rew.gz" >"$b.rew"
      awk -v meta="$b.meta" '
        BEGIN { while ((getline l < meta) > 0) { i = index(l, "="); m[substr(l, 1, i - 1)] = substr(l, i + 1) }
                printf "discount: %s\nvalues: reward\nstates: %s\nactions: %s\n", m["discount"], m["S"], m["A"] }
        FNR == 1 { ++f }
        f == 1 { print "T: " $1 " : " $2 " : " $3 " " $4 }
        f == 2 { print "R: " $1 " : " $2 " : * : * " $3 }' "$b.trans" "$b.rew" >"$b.mdp"
    fi
    local gamma
    gamma=$(sed -n 's/^discount=//p' "$b.meta")
    # AI-Toolbox with its own stopping rule: max|V_k - V_k-1| < tol, tol just above 1e-6 (not an error bound).
    run vi "$base" aitoolbox_default 0 "$AITB" "$b" 1e-6
    local n0 v0
    n0=$(sed -n 's/.*iterations \([0-9]*\).*/\1/p' "$LAST_RAW")
    v0=$(sed -n 's/.*variation \([^ ]*\).*/\1/p' "$LAST_RAW")
    metric vi "$base" aitoolbox_default 0 sweeps "$n0"
    metric vi "$base" aitoolbox_default 0 residual "$v0"
    # AI-Toolbox to the same guaranteed error: ||V_n - V*|| <= gamma/(1-gamma) * ||V_n - V_n-1||, so a
    # residual <= EPSILON*(1-gamma)/gamma guarantees ||V_n - V*|| <= EPSILON. Its program refuses a
    # tolerance <= 1e-6 (it would disable the test) and prints no residual when the test is off, so it
    # runs a fixed number of sweeps (tolerance 0): since the residual contracts by at least gamma per
    # sweep, n0 + ceil(ln(v0/tol)/ln(1/gamma)) sweeps guarantee it, from its own run's n0 sweeps and
    # final residual v0. (On these models the residual falls by exactly ~gamma per sweep - n0 = 270
    # sweeps take it from ~1 to ~1e-6 = 0.95^270 - so this is also the fewest sweeps, within one.)
    local tol hi
    tol=$(awk -v e="$EPSILON" -v g="$gamma" 'BEGIN {printf "%.6e", e * (1 - g) / g}')
    hi=$(awk -v n="$n0" -v v="$v0" -v t="$tol" -v g="$gamma" 'BEGIN {x = log(v / t) / log(1 / g); c = int(x); if (c < x) ++c; printf "%d", n + c}')
    metric vi "$base" aitoolbox_guaranteed 0 residual_tolerance "$tol"
    for rep in $(seq 1 "$REPS"); do
      run vi "$base" aitoolbox_guaranteed "$rep" "$AITB" "$b" 0 "$hi"
      local raw=$LAST_RAW
      metric vi "$base" aitoolbox_guaranteed "$rep" sweeps "$(sed -n 's/.*iterations \([0-9]*\).*/\1/p' "$raw")"
      metric vi "$base" aitoolbox_guaranteed "$rep" vi_cpu_s "$(sed -n 's/.*vi_cpu_s \([^ ]*\).*/\1/p' "$raw")"
      metric vi "$base" aitoolbox_guaranteed "$rep" vi_wall_s "$(sed -n 's/^time_s \([^ ]*\).*/\1/p' "$raw")"
      metric vi "$base" aitoolbox_guaranteed "$rep" meanV "$(sed -n 's/.*sumV \([^ ]*\).*/\1/p' "$raw" |
        awk -v s="$(sed -n 's/^S=//p' "$b.meta")" '{printf "%.10f", $1 / s}')"
      metric vi "$base" aitoolbox_guaranteed "$rep" per_sweep_ms "$(awk -v t="$(sed -n 's/^time_s \([^ ]*\).*/\1/p' "$raw")" \
        -v n="$hi" 'BEGIN {printf "%.4f", 1000 * t / n}')"
      for eps in "$EPSILON" 1e-12; do
        local tag=dtplan_vi_eps$eps
        run vi "$base" "$tag" "$rep" "$DTPLAN" solve "$b.mdp" --mdp --algorithm vi --epsilon "$eps" --json
        raw=$LAST_RAW
        metric vi "$base" "$tag" "$rep" sweeps "$(json "$raw" iterations)"
        metric vi "$base" "$tag" "$rep" bound "$(json "$raw" bound)"
        metric vi "$base" "$tag" "$rep" solve_s "$(json "$raw" time_s)"
        metric vi "$base" "$tag" "$rep" meanV "$(json "$raw" value_initial)"
        metric vi "$base" "$tag" "$rep" per_sweep_ms "$(awk -v t="$(json "$raw" time_s)" -v n="$(json "$raw" iterations)" \
          'BEGIN {printf "%.4f", 1000 * t / n}')"
      done
    done
    local d=dtplan_vi_eps$EPSILON d12=dtplan_vi_eps1e-12 a=aitoolbox_guaranteed
    say "-- $base (gamma $gamma)"
    say "   AI-Toolbox, its own rule (residual < 1e-6+: ||V - V*|| up to 1e-6*g/(1-g) = $(awk -v g="$gamma" 'BEGIN {printf "%.2g", 1e-6 * g / (1 - g)}'), not guaranteed):" \
      "$n0 sweeps, final residual $v0, VI call $(sed -n 's/^time_s \([^ ]*\).*/\1/p' "$OUT/raw/vi__${base}__aitoolbox_default__0.txt") s wall (one run)"
    say "   AI-Toolbox to guaranteed $EPSILON (residual <= eps(1-g)/g = $tol): $(med vi "$base" $a sweeps) sweeps," \
      "VI call $(med vi "$base" $a vi_wall_s) s wall / $(med vi "$base" $a vi_cpu_s) s CPU, $(med vi "$base" $a per_sweep_ms) ms/sweep (wall), whole process $(med vi "$base" $a cpu_s) s CPU, mean V $(med vi "$base" $a meanV)"
    say "   dtplan vi --epsilon $EPSILON: $(med vi "$base" $d sweeps) sweeps, bound $(med vi "$base" $d bound)," \
      "solve $(med vi "$base" $d solve_s) s wall, $(med vi "$base" $d per_sweep_ms) ms/sweep (wall), whole process $(med vi "$base" $d cpu_s) s CPU, mean V $(med vi "$base" $d meanV)"
    say "   dtplan vi --epsilon 1e-12 (more sweeps, for the time per sweep): $(med vi "$base" $d12 sweeps) sweeps," \
      "solve $(med vi "$base" $d12 solve_s) s wall, $(med vi "$base" $d12 per_sweep_ms) ms/sweep"
    say "   ratios AI-Toolbox/dtplan at the same guaranteed error: sweeps $(ratio "$(med vi "$base" $a sweeps)" "$(med vi "$base" $d sweeps)")x," \
      "time per sweep $(ratio "$(med vi "$base" $a per_sweep_ms)" "$(med vi "$base" $d12 per_sweep_ms)")x (eps 1e-12 run)," \
      "solve time (wall, solver call only) $(ratio "$(med vi "$base" $a vi_wall_s)" "$(med vi "$base" $d solve_s)")x;" \
      "|mean V difference| $(awk -v a="$(med vi "$base" $a meanV)" -v b="$(med vi "$base" $d meanV)" 'BEGIN {d = a - b; if (d < 0) d = -d; printf "%.2g", d}')"
  done
}

# ---------------------------------------------------------------------------------------------------
# DTMC checking: PRISM's explicit engine vs dtplan check on the same .tra/.lab. For an unbounded
# property PRISM runs with -ii (interval iteration: a guaranteed bound, as dtplan's) and -topological
# (SCC by SCC, as dtplan); its default (relative change 1e-6, no bound) and -ii alone once each, for
# reference. PRISM cannot read a
# .tra.gz: the gunzip is timed separately; dtplan is also run on the .tra.gz (its decompression
# child process is in its time).
section_dtmc() {
  say "== DTMC checking: PRISM vs dtplan check   (load $(load))"
  echo "load_before_dtmc: $(load)" >>"$OUT/machine.txt"
  # name | property | PRISM's flags for the timed runs (the same method as dtplan's)
  #   nand_40_1, P=? [ F "target" ]: dtplan decides it by graph precomputation and single-state SCCs;
  #     PRISM's counterpart is -ii (interval iteration, a guaranteed bound) -topological (SCC by SCC)
  #   herman13, P=? [ F<=50 "target" ]: 50 matrix-vector steps in both (exact up to rounding)
  local spec name prop flags
  for spec in 'nand_40_1|P=? [ F "target" ]|-ii -topological' 'herman13|P=? [ F<=50 "target" ]|'; do
    IFS='|' read -r name prop flags <<<"$spec"
    local src=$BENCH_DATA/dtmc/$name w=$WORK/$name main=prism${flags:+_$(echo "$flags" | tr -d ' -' )}
    [ -z "$flags" ] && main=prism_default
    run dtmc "$name" gunzip 0 sh -c "gunzip -c '$src/$name.tra.gz' > '$w.tra'"
    cp "$src/$name.lab" "$w.lab"
    if [ -n "$flags" ]; then
      run dtmc "$name" prism_default 0 "$PRISM" -importtrans "$w.tra" -importlabels "$w.lab" -dtmc -ex -pf "$prop"
      run dtmc "$name" prism_ii 0 "$PRISM" -importtrans "$w.tra" -importlabels "$w.lab" -dtmc -ex -ii -pf "$prop"
    fi
    for rep in $(seq 1 "$REPS"); do
      # shellcheck disable=SC2086
      run dtmc "$name" "$main" "$rep" "$PRISM" -importtrans "$w.tra" -importlabels "$w.lab" -dtmc -ex $flags -pf "$prop"
      local raw=$LAST_RAW
      metric dtmc "$name" "$main" "$rep" build_s "$(sed -n 's/^Time for model construction: \([0-9.]*\).*/\1/p' "$raw")"
      metric dtmc "$name" "$main" "$rep" check_s "$(sed -n 's/^Time for model checking: \([0-9.]*\).*/\1/p' "$raw")"
      metric dtmc "$name" "$main" "$rep" value "$(sed -n 's/^Result: \([^ ]*\).*/\1/p' "$raw")"
      for variant in tra tra.gz; do
        local input=$w.tra tag=dtplan_tra
        [ "$variant" = tra.gz ] && input=$src/$name.tra.gz tag=dtplan_tragz
        run dtmc "$name" "$tag" "$rep" "$DTPLAN" check "$input" "$w.lab" "$prop" --precision 1e-6 --json
        raw=$LAST_RAW
        for key in load_s time_s iterations status error_bound value method; do
          metric dtmc "$name" "$tag" "$rep" "$key" "$(json "$raw" $key)"
        done
      done
    done
    local first=$OUT/raw/dtmc__${name}__${main}__1.txt
    say "-- $name, $prop: $(sed -n 's/^States: *\([0-9]*\).*/\1/p' "$first" | head -1) states; gunzip of the .tra.gz $(med dtmc "$name" gunzip wall_s) s wall"
    if [ -n "$flags" ]; then
      local pd=$OUT/raw/dtmc__${name}__prism_default__0.txt pi=$OUT/raw/dtmc__${name}__prism_ii__0.txt
      say "   PRISM -ex (default: relative change 1e-6, no bound; one run): $(med dtmc "$name" prism_default wall_s) s wall, $(med dtmc "$name" prism_default cpu_s) s CPU;" \
        "$(grep -m1 -E 'took [0-9]+ iterations' "$pd" | sed 's/ and .*//')"
      say "   PRISM -ex -ii (one run): $(med dtmc "$name" prism_ii wall_s) s wall, $(med dtmc "$name" prism_ii cpu_s) s CPU; $(grep -m1 -E 'took [0-9]+ iterations' "$pi" | sed 's/ and .*//')"
    fi
    say "   PRISM -ex $flags: $(med dtmc "$name" "$main" wall_s) s wall, $(med dtmc "$name" "$main" cpu_s) s CPU" \
      "(its build $(med dtmc "$name" "$main" build_s) s + check $(med dtmc "$name" "$main" check_s) s), value $(med dtmc "$name" "$main" value);" \
      "$(grep -m1 -E 'took [0-9]+ iterations|iterations' "$first" | sed 's/ and .*//')"
    for tag in dtplan_tra dtplan_tragz; do
      say "   dtplan check ($tag): $(med dtmc "$name" $tag wall_s) s wall, $(med dtmc "$name" $tag cpu_s) s CPU" \
        "(its load $(med dtmc "$name" $tag load_s) s + check $(med dtmc "$name" $tag time_s) s), value $(med dtmc "$name" $tag value)," \
        "status $(awk -F'\t' -v c="$name" -v t=$tag '$2 == c && $3 == t && $5 == "status" {print $6; exit}' "$OUT/metrics.tsv")," \
        "error bound $(med dtmc "$name" $tag error_bound), iterations $(med dtmc "$name" $tag iterations)"
    done
    say "   ratios PRISM -ex $flags / dtplan on the same .tra: wall $(ratio "$(med dtmc "$name" "$main" wall_s)" "$(med dtmc "$name" dtplan_tra wall_s)")x," \
      "CPU $(ratio "$(med dtmc "$name" "$main" cpu_s)" "$(med dtmc "$name" dtplan_tra cpu_s)")x;" \
      "check step only (PRISM 'model checking' / dtplan time_s) $(ratio "$(med dtmc "$name" "$main" check_s)" "$(med dtmc "$name" dtplan_tra time_s)")x;" \
      "PRISM (+ gunzip) / dtplan on the .tra.gz: wall $(ratio "$(awk -v a="$(med dtmc "$name" "$main" wall_s)" -v b="$(med dtmc "$name" gunzip wall_s)" 'BEGIN {print a + b}')" "$(med dtmc "$name" dtplan_tragz wall_s)")x"
  done
}

# ---------------------------------------------------------------------------------------------------
# POMDPs: SARSOP (pomdpsol) vs dtplan solve --algorithm sarsop to the same target gap at the start
# belief, both writing their policy. SARSOP's own time column is CPU seconds of the solve (its parse
# is printed apart); dtplan's time_s is the solve's wall time; the whole-process CPU of both is GNU time's.
solve_pomdp_pair() {
  local section=$1 case=$2 file=$3
  for rep in $(seq 1 "$REPS"); do
    run "$section" "$case" sarsop "$rep" "$POMDPSOL" "$file" --precision "$PRECISION" -o "$WORK/$case.sarsop.policy"
    local raw=$LAST_RAW last
    last=$(grep -A2 -- '^ Time ' "$raw" | tail -1)
    metric "$section" "$case" sarsop "$rep" solve_cpu_s "$(echo "$last" | awk '{print $1}')"
    metric "$section" "$case" sarsop "$rep" lower "$(echo "$last" | awk '{print $4}')"
    metric "$section" "$case" sarsop "$rep" upper "$(echo "$last" | awk '{print $5}')"
    metric "$section" "$case" sarsop "$rep" gap "$(echo "$last" | awk '{print $6}')"
    metric "$section" "$case" sarsop "$rep" load_s "$(sed -n 's/.*loading time *: *\([0-9.]*\).*/\1/p' "$raw" | head -1)"
    run "$section" "$case" dtplan "$rep" "$DTPLAN" solve "$file" --algorithm sarsop --precision "$PRECISION" \
      --policy "$WORK/$case.dtplan.policy" --json
    raw=$LAST_RAW
    for key in time_s lower upper gap status; do metric "$section" "$case" dtplan "$rep" $key "$(json "$raw" $key)"; done
  done
  say "-- $case ($(basename "$file"))"
  say "   SARSOP --precision $PRECISION: solve $(med "$section" "$case" sarsop solve_cpu_s) s CPU (its column; parse $(med "$section" "$case" sarsop load_s) s)," \
    "whole process $(med "$section" "$case" sarsop cpu_s) s CPU / $(med "$section" "$case" sarsop wall_s) s wall, [$(med "$section" "$case" sarsop lower), $(med "$section" "$case" sarsop upper)] gap $(med "$section" "$case" sarsop gap)"
  say "   dtplan sarsop --precision $PRECISION: solve $(med "$section" "$case" dtplan time_s) s wall," \
    "whole process $(med "$section" "$case" dtplan cpu_s) s CPU / $(med "$section" "$case" dtplan wall_s) s wall, [$(med "$section" "$case" dtplan lower), $(med "$section" "$case" dtplan upper)] gap $(med "$section" "$case" dtplan gap)," \
    "status $(awk -F'\t' -v c="$case" '$2 == c && $3 == "dtplan" && $5 == "status" {print $6; exit}' "$OUT/metrics.tsv")"
  say "   ratio SARSOP/dtplan, whole-process CPU: $(ratio "$(med "$section" "$case" sarsop cpu_s)" "$(med "$section" "$case" dtplan cpu_s)")x;" \
    "solve only (SARSOP CPU / dtplan wall): $(ratio "$(med "$section" "$case" sarsop solve_cpu_s)" "$(med "$section" "$case" dtplan time_s)")x"
}

section_sarsop() {
  say "== SARSOP vs dtplan's SARSOP-like solver, target gap $PRECISION   (load $(load))"
  echo "load_before_sarsop: $(load)" >>"$OUT/machine.txt"
  solve_pomdp_pair sarsop 4x3.95 "$BENCH_DATA/pomdp/cassandra/4x3.95.POMDP"
  solve_pomdp_pair sarsop RockSample_4_4 "$BENCH_DATA/pomdp/rocksample-zmdp/RockSample_4_4.pomdp"
  solve_pomdp_pair sarsop saci-s100-a10-z31 "$BENCH_DATA/pomdp/pomdpfiles-jl/saci-s100-a10-z31.POMDP"
}

# Parsing a large .pomdp: SARSOP's own "loading time" (CPU: parse and model set-up, printed before it
# solves; --timeout 1 ends the solve after it) vs dtplan info (parse, model check, summary: the whole process).
section_parse() {
  say "== parsing RockSample_7_8.pomdp: SARSOP vs dtplan   (load $(load))"
  echo "load_before_parse: $(load)" >>"$OUT/machine.txt"
  local file=$BENCH_DATA/pomdp/rocksample-zmdp/RockSample_7_8.pomdp case=RockSample_7_8
  for rep in $(seq 1 "$REPS"); do
    run parse $case sarsop "$rep" "$POMDPSOL" "$file" --timeout 1 -o "$WORK/$case.sarsop.policy"
    metric parse $case sarsop "$rep" load_s "$(sed -n 's/.*loading time *: *\([0-9.]*\).*/\1/p' "$LAST_RAW" | head -1)"
    run parse $case dtplan "$rep" "$DTPLAN" info "$file"
  done
  say "-- $case ($(du -m "$file" | cut -f1) MB)"
  say "   SARSOP loading time (its own, CPU): $(med parse $case sarsop load_s) s; whole process (with a 1 s solve): $(med parse $case sarsop cpu_s) s CPU / $(med parse $case sarsop wall_s) s wall"
  say "   dtplan info, whole process: $(med parse $case dtplan cpu_s) s CPU / $(med parse $case dtplan wall_s) s wall, peak RSS $(med parse $case dtplan maxrss_kb) KB"
  say "   ratio SARSOP loading / dtplan info (CPU): $(ratio "$(med parse $case sarsop load_s)" "$(med parse $case dtplan cpu_s)")x"
}

# The static-ball POMDP of the Figure 6 table, generated by dtplan, both solvers on that same file.
section_static() {
  say "== static-ball POMDP (dtplan generate fig6_pomdp_static.json), SARSOP vs dtplan   (load $(load))"
  echo "load_before_static: $(load)" >>"$OUT/machine.txt"
  run static generate dtplan 0 "$DTPLAN" generate examples/icub_catch/configs/fig6_pomdp_static.json "$WORK/static.pomdp"
  say "   $(head -1 "$LAST_RAW")"
  solve_pomdp_pair static fig6_pomdp_static "$WORK/static.pomdp"
}

for s in "${sections[@]}"; do reset_section "$s"; "section_$s"; done
echo "load_at_end: $(load)" >>"$OUT/machine.txt"
say "(raw outputs: $OUT)"
