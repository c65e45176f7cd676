#!/usr/bin/env bash
# Installs the Debian packages dtplan needs, if any is missing. Idempotent and
# quiet when everything is there. Run by test.sh and demo.sh; extra package
# names given as arguments are installed too (demo.sh adds python3-matplotlib
# for the plots, which the tests do not need).
set -euo pipefail

# The third line: Open MPI, for the MPI back end (DTPLAN_WITH_MPI, include/dtplan/distributed/) and its tests.
# The last line: the Python package (python/, DTPLAN_BUILD_PYTHON) and its pytest suite.
DTPLAN_PACKAGES=(g++ cmake ninja-build libeigen3-dev libboost-graph-dev doctest-dev libccd-dev
                 nlohmann-json3-dev libbenchmark-dev libcli11-dev
                 libopenmpi-dev openmpi-bin
                 python3-dev pybind11-dev python3-pybind11 python3-numpy python3-scipy python3-pytest "$@")

missing=()
for pkg in "${DTPLAN_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
if ((${#missing[@]})); then
  echo "dtplan: installing missing packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
