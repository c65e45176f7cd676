#!/usr/bin/env bash
# Installs what is missing, builds the dtplan tool and runs the paper's experiment end to end:
# first on the authors' protocol (examples/icub_catch/configs/authors_*.json: their static-ball
# domain, their simulator and the chain their model checker was given, written as a PRISM module
# NAME.authors.pm, checked by PRISM too when ../shared/anchors/prism and Java are present); then
# for every configuration of the paper's Figure 6 (examples/icub_catch/configs/fig6_*.json),
# `dtplan catch` generates the model, plans the policy, checks it for safety, repairs or
# re-synthesises it when P(collision) > epsilon, and runs it in the continuous-space simulator
# with the iCub arm; then `paper_tables` prints Figure 6 and Figure 7 beside the paper's figures,
# and scripts/plot_*.py draw the scene, P(collision) against sigma, the safety trade-off and the
# POMDP solver's bounds against time.
#
# Environment (all optional):
#   DTPLAN_BUILD_DIR  build directory (default build/release, the `release` CMake preset)
#   DTPLAN_OUT        output directory (default out)
#   DEMO_EPISODES     simulated episodes per configuration (default 1000)
#   DEMO_ALL_MODELS=1 write the .pomdp/.pomdpx of every configuration; by default only those of
#                     the noiseless MDP and of the POMDP (a few MB), since the noisy MDPs' are
#                     ~100 MB each and take most of the run to write
# Takes about 3 minutes after the build on 2 shared cores (most of it the repair and synthesis of
# the three arm rows), and writes about 100 MB.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${DTPLAN_BUILD_DIR:-build/release}
out=${DTPLAN_OUT:-out}
episodes=${DEMO_EPISODES:-1000}
start_s=$(date +%s)

bash scripts/install_deps.sh python3-matplotlib

echo "== build ($build)"
cmake --preset release -B "$build" -G Ninja -DDTPLAN_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" -j "$(nproc)" --target dtplan_cli paper_tables
dtplan=$build/bin/dtplan
tables=$build/benchmarks/paper_tables
mkdir -p "$out"

echo "== the authors' protocol on each of their configurations (dtplan catch)"
prism=${DTPLAN_ANCHORS:-../shared/anchors}/prism/bin/prism
for config in examples/icub_catch/configs/authors_*.json; do
  name=$(basename "$config" .json)
  echo "-- $name"
  status=0
  "$dtplan" catch "$config" --out "$out/$name" --model-files none || status=$?
  if [ "$status" -gt 1 ]; then echo "   dtplan catch failed on $config (status $status); continuing" >&2; fi
  if [ -x "$prism" ] && command -v java >/dev/null 2>&1 && [ -f "$out/$name/$name.authors.pm" ]; then
    echo "   PRISM on $name.authors.pm:"
    "$prism" "$out/$name/$name.authors.pm" -ex -pf 'P=? [ F "unsafe" ]' 2>&1 | grep -E "^(States|Transitions|Result)" |
      sed 's/^/     /' | tee "$out/$name/$name.prism.txt" || true
  fi
done

echo "== the pipeline on each Figure 6 configuration (dtplan catch, iCub agent)"
for config in examples/icub_catch/configs/fig6_*.json; do
  name=$(basename "$config" .json)
  models=none
  case "$name" in fig6_free_nonoise | fig6_pomdp_static) models=all ;; esac
  if [ "${DEMO_ALL_MODELS:-0}" = 1 ]; then models=all; fi
  echo "-- $name"
  status=0
  "$dtplan" catch "$config" --out "$out/$name" --agent icub --episodes "$episodes" --timeout 30 \
    --model-files "$models" || status=$?
  if [ "$status" -eq 1 ]; then echo "   (unsafe beyond epsilon and not repairable: counterexample in $out/$name/)"; fi
  if [ "$status" -gt 1 ]; then echo "   dtplan catch failed on $config (status $status); continuing" >&2; fi
done

echo "== the paper's tables (paper_tables)"
"$tables" examples/icub_catch/configs --out "$out" --episodes "$episodes" --pomdp-timeout 30 \
  --bounds-model tests/data/tiger.pomdp | tee "$out/paper_tables.txt"

if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "== plots"
  for name in fig6_free_s1 fig6_arm_s1 fig6_arm_s3; do
    if [ -f "$out/$name/$name.traces.csv" ]; then
      /usr/bin/python3 scripts/plot_scene.py "$out/$name/$name.traces.csv" "examples/icub_catch/configs/$name.json" \
        "$out/$name/scene"
    fi
  done
  /usr/bin/python3 scripts/plot_safety.py "$out"
  /usr/bin/python3 scripts/plot_fig7a.py "$out"
  /usr/bin/python3 scripts/plot_tradeoff.py "$out"
  /usr/bin/python3 scripts/plot_pomdp_bounds.py "$out/pomdp_bounds" "$out/fig6_pomdp_static.bounds.csv" \
    "$out/tiger.bounds.csv"
else
  echo "== plots skipped: /usr/bin/python3 has no matplotlib (apt-get install python3-matplotlib)"
fi
echo "== artefacts in $out/ ($(du -sh "$out" | cut -f1)), $(($(date +%s) - start_s)) s in all"
ls "$out"
