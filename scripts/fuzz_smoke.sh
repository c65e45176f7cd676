#!/usr/bin/env bash
# A short run of every libFuzzer target of the readers (tests/fuzz/fuzz_*.cpp) on its seed corpus,
# when clang 14 is present: a crash, a leak or an input over the time limit fails the script.
#   scripts/fuzz_smoke.sh            15 s per target
#   FUZZ_SECONDS=600 scripts/fuzz_smoke.sh   the 10-minute runs
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang++-14 >/dev/null 2>&1; then
  echo "fuzz: clang++-14 absent, the fuzz targets were not run (SKIPPED)"
  exit 0
fi
seconds=${FUZZ_SECONDS:-15}
start=$(date +%s)
cmake --preset fuzz -G Ninja >/dev/null
targets=()
for source in tests/fuzz/fuzz_*.cpp; do targets+=("$(basename "$source" .cpp)"); done
cmake --build build/io-fuzz -j "$(nproc)" --target "${targets[@]}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for target in "${targets[@]}"; do
  name=${target#fuzz_}
  seeds=(tests/fuzz/corpus/"$name")
  case "$name" in cassandra | pomdpx) seeds=(tests/data tests/data/bad) ;; esac
  mkdir -p "$work/$name"
  dict=()
  if [ -f "tests/fuzz/$name.dict" ]; then dict=(-dict="tests/fuzz/$name.dict"); fi
  echo "fuzz: $target for ${seconds} s"
  build/io-fuzz/tests/fuzz/"$target" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/$name-" "$work/$name" "${seeds[@]}" >"$work/$name.log" 2>&1 || {
    tail -n 40 "$work/$name.log"
    echo "fuzz: $target found a failing input (above)" >&2
    exit 1
  }
  grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$work/$name.log" | sed "s/^/  /"
done
echo "fuzz: ${#targets[@]} targets clean in $(( $(date +%s) - start )) s"
