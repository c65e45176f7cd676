#!/bin/bash
# same_output.sh BIN TAG: runs stopped by a gap (deterministic: no clock in the result), JSON to /tmp/h-sarsop/cmp/TAG.<file>.json;
# lower, upper, iterations, backups, beliefs, upper_points, alpha_vectors must not change between builds
B=/work/shared/benchmarks/pomdp
bin=$1; tag=$2
run() { $bin solve $B/$1 --algorithm sarsop --precision $2 --timeout 120 --json > /tmp/h-sarsop/cmp/$tag.$(basename $1).json 2>&1; }
run sarsop/Tiger.pomdp 1e-3
run cassandra/4x3.95.POMDP 1e-3
run rocksample-zmdp/RockSample_4_4.pomdp 1e-3
run sarsop/Hallway.pomdp 0.3
run sarsop-pomdpx/Hallway.pomdpx 0.3
run sarsop-pomdpx/RockSample_7_8.pomdpx 4.5
run pomdpfiles-jl/saci-s100-a10-z31.POMDP 1e-3
run sarsop/TagAvoid.pomdp 5
