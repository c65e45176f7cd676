#!/usr/bin/env bash
# A rank that fails while the others wait in a collective ends the whole job: exit status 2 and the failing rank's
# message, within the timeout (never a hang).   abort.sh MPIEXEC TEST_DISTRIBUTED
set -uo pipefail
mpiexec=$1 binary=$2
extra=()
if "$mpiexec" --version 2>/dev/null | grep -q "Open MPI\|OpenRTE"; then extra=(--oversubscribe); fi
out=$(timeout 60 "$mpiexec" -n 2 "${extra[@]}" "$binary" --fail-on-last-rank 2>&1)
status=$?
echo "$out"
echo "exit status $status"
[ "$status" -eq 2 ] || { echo "expected exit status 2 (MPI_Abort with code 2); 124 means it hung"; exit 1; }
grep -q "error on rank 1 of 2: a failure on the last rank only" <<< "$out" || { echo "the failing rank's message is missing"; exit 1; }
