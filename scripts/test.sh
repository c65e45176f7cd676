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
# The Python package and its pytest suite (python/) build with every preset but the sanitizer ones
# (an instrumented extension needs the sanitizer runtime preloaded into the interpreter);
# DTPLAN_BUILD_PYTHON=OFF scripts/test.sh leaves it out.
python=ON
case "$preset" in asan | fuzz) python=OFF ;; esac
# The MPI back end and its tests (run under mpirun with 1, 2 and 4 ranks) where MPI is installed, except under
# the sanitizers (Open MPI's own allocations would read as leaks); DTPLAN_WITH_MPI=OFF scripts/test.sh leaves it out.
mpi=OFF
if command -v mpiexec >/dev/null && { [ -e /usr/include/x86_64-linux-gnu/mpi/mpi.h ] || [ -e /usr/lib/x86_64-linux-gnu/openmpi/include/mpi.h ]; }; then
  mpi=ON
fi
case "$preset" in asan | fuzz) mpi=OFF ;; esac
cmake --preset "$preset" -G Ninja -DDTPLAN_BUILD_PYTHON="${DTPLAN_BUILD_PYTHON:-$python}" \
  -DDTPLAN_WITH_MPI="${DTPLAN_WITH_MPI:-$mpi}" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs"
echo "dtplan: tests of preset '$preset' passed in $(( $(date +%s) - start )) s"
