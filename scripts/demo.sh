#!/usr/bin/env bash
# Installs what is missing, builds the dtplan tool and runs what the pipeline has
# so far, writing artefacts to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh

cmake --preset release -G Ninja >/dev/null
cmake --build --preset release -j "$(nproc)" --target dtplan_cli
dtplan=build/release/bin/dtplan
mkdir -p out

echo "== dtplan --help"
"$dtplan" --help
for model in tests/data/tiger.pomdp; do
  if [ -f "$model" ] && "$dtplan" info --help >/dev/null 2>&1; then
    echo "== dtplan info $model"
    "$dtplan" info "$model"
  fi
done
