#!/usr/bin/env bash
# `mpirun -np K dtplan solve|check ...` prints the JSON of one process (plus ranks, halo_values, comm_s), once:
#   cli_mpi.sh DTPLAN K MPIEXEC
# Writes a random MDP (.mdp) and a random DTMC (PRISM .tra/.lab/.srew) of a few hundred states, solves and checks
# them with one process (no launcher: the single-process solvers, the truth) and under mpirun with K ranks, and
# compares: solve's iterations, status and bound equal, its values file identical, value_initial within the
# bound; check's value within the two error bounds, the other keys equal. Then: a request no distributed solver
# fits fails with exit status 2 on K > 1 ranks (and runs on one), a missing file fails with 2, never hangs.
set -euo pipefail
dtplan=$1 ranks=$2 mpiexec=$3
py=/usr/bin/python3
[ -x "$py" ] || py=python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpi=("$mpiexec" -n "$ranks")
if "$mpiexec" --version 2>/dev/null | grep -q "Open MPI\|OpenRTE"; then mpi+=(--oversubscribe); fi
run() { timeout 120 "$@"; }

"$py" - "$work" <<'PY'
import random, sys
work = sys.argv[1]
rng = random.Random(2026)
n, A = 300, 3
with open(f"{work}/random.mdp", "w") as f:
    f.write(f"discount: 0.9\nvalues: reward\nstates: {n}\nactions: {A}\n")
    for a in range(A):
        for s in range(n):
            succ = sorted(rng.sample(range(n), 4))
            w = [rng.random() + 0.01 for _ in succ]
            for t, x in zip(succ, w):
                f.write(f"T: {a} : {s} : {t} {x / sum(w)!r}\n")
            f.write(f"R: {a} : {s} : * : * {rng.random()!r}\n")
rows = []
goal = set(rng.sample(range(n), 15)) | {0}
for s in range(n):
    if s in goal or rng.random() < 0.05:
        rows.append((s, s, 1.0)); continue
    succ = sorted(rng.sample(range(n), 3))
    w = [rng.random() + 0.01 for _ in succ]
    rows += [(s, t, x / sum(w)) for t, x in zip(succ, w)]
with open(f"{work}/chain.tra", "w") as f:
    f.write(f"{n} {len(rows)}\n")
    for s, t, p in rows: f.write(f"{s} {t} {p!r}\n")
with open(f"{work}/chain.lab", "w") as f:
    f.write('0="init" 1="goal"\n')
    f.write(f"{n // 2}: 0\n")
    for s in sorted(goal): f.write(f"{s}: 1\n")
with open(f"{work}/chain.srew", "w") as f:
    f.write(f"{n} {n}\n")
    for s in range(n): f.write(f"{s} {rng.random()!r}\n")
PY

# solve: one process, then K ranks.
run "$dtplan" solve "$work/random.mdp" --mdp --epsilon 1e-8 --json --values "$work/one.csv" > "$work/one.json"
run "${mpi[@]}" "$dtplan" solve "$work/random.mdp" --mdp --epsilon 1e-8 --json --values "$work/many.csv" > "$work/many.json"
cmp "$work/one.csv" "$work/many.csv"
"$py" - "$work/one.json" "$work/many.json" "$ranks" <<'PY'
import json, sys
one, many, ranks = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
assert set(many) == set(one) | {"ranks", "halo_values", "comm_s"}, (sorted(one), sorted(many))
for k in one:
    if k not in ("time_s", "value_initial"): assert one[k] == many[k], (k, one[k], many[k])
assert abs(one["value_initial"] - many["value_initial"]) <= one["bound"] + many["bound"], (one, many)
assert many["ranks"] == ranks and many["comm_s"] >= 0 and (many["halo_values"] > 0) == (ranks > 1), many
print(f"solve: {ranks} ranks: same JSON, {many['halo_values']} halo values per sweep, comm {many['comm_s']:.4f} s")
PY

# --progress: rank 0's lines carry the bounds on the start's value (reduced over the ranks).
run "${mpi[@]}" "$dtplan" solve "$work/random.mdp" --mdp --epsilon 1e-12 --progress > /dev/null 2> "$work/progress.err"
grep -q "value_iteration: iteration 1, .*bounds \[[-0-9]" "$work/progress.err" \
  || { echo "no progress line with bounds:"; cat "$work/progress.err"; exit 1; }
! grep -qi "nan" "$work/progress.err" || { echo "progress bounds are NaN:"; cat "$work/progress.err"; exit 1; }

# check --values: the per-state answers gathered on rank 0, within the bounds of one process's.
run "$dtplan" check "$work/chain.tra" "$work/chain.lab" 'P=? [ F "goal" ]' --values "$work/v1.csv" > /dev/null
run "${mpi[@]}" "$dtplan" check "$work/chain.tra" "$work/chain.lab" 'P=? [ F "goal" ]' --values "$work/vK.csv" > /dev/null
"$py" - "$work/v1.csv" "$work/vK.csv" <<'PY'
import csv, sys
one, many = list(csv.DictReader(open(sys.argv[1]))), list(csv.DictReader(open(sys.argv[2])))
assert len(one) == len(many) == 300, (len(one), len(many))
for a, b in zip(one, many):
    assert a["state"] == b["state"]
    # Both intervals hold the exact value: they overlap.
    assert float(b["lower"]) <= float(a["upper"]) + 1e-12 and float(a["lower"]) <= float(b["upper"]) + 1e-12, (a, b)
print("check --values: 300 states, the intervals overlap one process's")
PY

# check: reachability, a bound, an expected reward.
for property in 'P=? [ F "goal" ]' 'P>=0.3 [ F "goal" ]' 'R=? [ F "goal" ]' 'P=? [ F<=8 "goal" ]'; do
  run "$dtplan" check "$work/chain.tra" "$work/chain.lab" "$property" --srew "$work/chain.srew" --json > "$work/c1.json" || true
  run "${mpi[@]}" "$dtplan" check "$work/chain.tra" "$work/chain.lab" "$property" --srew "$work/chain.srew" --json \
    > "$work/cK.json" || true
  "$py" - "$work/c1.json" "$work/cK.json" "$ranks" "$property" <<'PY'
import json, sys
one, many, ranks, prop = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3]), sys.argv[4]
assert set(many) == set(one) | {"ranks", "halo_values", "comm_s"}, (sorted(one), sorted(many))
for k in ("property", "states", "transitions", "method", "precision", "holds", "infinite", "undecided"):
    assert one.get(k) == many.get(k), (prop, k, one.get(k), many.get(k))
if one["value"] is not None:
    assert abs(one["value"] - many["value"]) <= one["error_bound"] + many["error_bound"] + 1e-12, (prop, one, many)
else:
    assert many["value"] is None
assert many["ranks"] == ranks
print(f"check {prop}: {ranks} ranks: value {many['value']} (one process {one['value']})")
PY
done

# What no distributed solver fits: Gauss–Seidel.
status=0
run "${mpi[@]}" "$dtplan" solve "$work/random.mdp" --mdp --algorithm gs --json > "$work/gs.json" 2> "$work/gs.err" || status=$?
if [ "$ranks" -gt 1 ]; then
  [ "$status" -eq 2 ] || { echo "gs on $ranks ranks: exit status $status, expected 2"; cat "$work/gs.err"; exit 1; }
  grep -q "distributes --algorithm vi" "$work/gs.err"
else
  [ "$status" -eq 0 ] || { echo "gs on one rank: exit status $status"; cat "$work/gs.err"; exit 1; }
  grep -q '"algorithm": "gs"' "$work/gs.json"
fi
# A missing file: every rank fails alike, exit status 2.
status=0
run "${mpi[@]}" "$dtplan" solve "$work/absent.mdp" --mdp > /dev/null 2> "$work/absent.err" || status=$?
[ "$status" -eq 2 ] || { echo "missing file: exit status $status, expected 2"; cat "$work/absent.err"; exit 1; }
echo "dtplan under mpirun with $ranks ranks: the same answers as one process"
