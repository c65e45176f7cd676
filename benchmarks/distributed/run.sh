#!/usr/bin/env bash
# The MPI back end's figures: strong scaling 1 -> 2 ranks and the halo of the catch task under a block partition.
#   benchmarks/distributed/run.sh BUILD_DIR OUT_DIR
# BUILD_DIR: a build with -DDTPLAN_WITH_MPI=ON -DDTPLAN_BUILD_BENCHMARKS=ON and the mpi_scaling target built.
# Writes OUT_DIR/scaling.jsonl (one line per run, with the load average before it) and OUT_DIR/halo.jsonl;
# benchmarks/distributed/estimate.py turns them into the tables of benchmarks/distributed/README.md.
set -euo pipefail
build=$1 out=$2
mkdir -p "$out"
bin=$build/benchmarks/mpi_scaling
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=(mpiexec --oversubscribe)
: > "$out/scaling.jsonl"
for rep in 1 2 3; do
  for args in "solve catch 20 0" "solve catch 20 1" "solve random 100000 16 8"; do
    for np in 1 2; do
      load=$(cut -d' ' -f1 /proc/loadavg)
      line=$("${mpi[@]}" -n "$np" "$bin" $args)
      echo "${line%\}},\"load_before\":$load,\"rep\":$rep}" >> "$out/scaling.jsonl"
    done
  done
done
: > "$out/halo.jsonl"
for args in "halo paper 0" "halo paper 1" "halo paper 3" "halo catch 40 0" "halo catch 40 1"; do
  "$bin" $args >> "$out/halo.jsonl"
done
echo "wrote $out/scaling.jsonl and $out/halo.jsonl"
