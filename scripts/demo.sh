#!/usr/bin/env bash
# Installs what is missing, builds the dtplan tool and runs the paper's experiment end to end:
# for every configuration of the paper's Figure 6 (examples/icub_catch/configs/fig6_*.json),
# `dtplan catch` generates the model, plans the policy, checks it for safety and runs it in the
# continuous-space simulator; then `paper_tables` prints Figure 6 and Figure 7 beside the
# paper's figures, and scripts/plot_*.py draw the scene, P(collision) and the POMDP bounds.
# Everything is written under out/. Takes a few minutes after the build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh python3-matplotlib

cmake --preset release -G Ninja -DDTPLAN_BUILD_BENCHMARKS=ON >/dev/null
cmake --build --preset release -j "$(nproc)" --target dtplan_cli paper_tables
dtplan=build/release/bin/dtplan
tables=build/release/benchmarks/paper_tables
mkdir -p out

echo "== the pipeline on each Figure 6 configuration (dtplan catch)"
for config in examples/icub_catch/configs/fig6_*.json; do
  name=$(basename "$config" .json)
  echo "-- $name"
  status=0
  "$dtplan" catch "$config" --out "out/$name" --episodes 1000 --timeout 30 || status=$?
  if [ "$status" -eq 1 ]; then echo "   (the policy is unsafe beyond epsilon: counterexample in out/$name/)"; fi
  if [ "$status" -gt 1 ]; then echo "   dtplan catch failed on $config (status $status); continuing" >&2; fi
done

echo "== the paper's tables (paper_tables)"
"$tables" examples/icub_catch/configs --out out --episodes 1000 --pomdp-timeout 30 | tee out/paper_tables.txt

if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "== plots"
  for name in fig6_free_s1 fig6_arm_s1 fig6_arm_s3; do
    if [ -f "out/$name/$name.traces.csv" ]; then
      /usr/bin/python3 scripts/plot_scene.py "out/$name/$name.traces.csv" "examples/icub_catch/configs/$name.json" \
        "out/$name/scene"
    fi
  done
  /usr/bin/python3 scripts/plot_safety.py out
  if [ -f out/fig6_pomdp_static/fig6_pomdp_static.bounds.csv ]; then
    /usr/bin/python3 scripts/plot_pomdp_bounds.py out/fig6_pomdp_static/fig6_pomdp_static.bounds.csv \
      out/fig6_pomdp_static/bounds --paper-seconds 84639
  fi
else
  echo "== plots skipped: /usr/bin/python3 has no matplotlib (apt-get install python3-matplotlib)"
fi
echo "== artefacts in out/"
ls out
