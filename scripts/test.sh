#!/usr/bin/env bash
# Installs what is missing, configures (Release, -O3, assertions on), builds and
# runs every test with ctest. Exits non-zero on any failure.
#   scripts/test.sh            the release preset, in build/release
#   PRESET=asan scripts/test.sh  the sanitizer preset
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh

preset=${PRESET:-release}
jobs=${JOBS:-$(nproc)}
start=$(date +%s)
cmake --preset "$preset" -G Ninja >/dev/null
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs"
echo "dtplan: tests of preset '$preset' passed in $(( $(date +%s) - start )) s"
