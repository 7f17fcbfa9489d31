#!/usr/bin/env bash
# `repose sweep` under mpirun: the sweep of a small chute (lowered until the flow stops, theta_r
# bisected once, raised until it flows again) on 2 ranks takes the one-process sweep's decisions
# (the same stages, angles, outcomes and brackets), holds the same per-stage thermo and analysis
# to reduction rounding and ends with the same particles, bit for bit. SIGUSR1 sent to one of its
# ranks only after some windows stops both at one thermo line: the job exits 128 + 10 with one
# message (no MPI_Abort) and resumes on one process to the same output again.
#   test_mpi_sweep.sh REPOSE_BINARY MPIEXEC [MPIEXEC_FLAGS...]
set -euo pipefail
repose=$1; shift
source "$(dirname "$0")/signal_when.sh"
mpiexec=("$@")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1 OMP_PROC_BIND=false
sweep=("$(dirname "$0")/small_sweep.toml" --set sweep.bisections=1)
out() { echo "--set output.file=\"$tmp/$1.h5\""; }
"$repose" sweep "${sweep[@]}" $(out one) > "$tmp/one.log" 2>&1 || { cat "$tmp/one.log"; exit 1; }
"${mpiexec[@]}" -np 2 "$repose" sweep "${sweep[@]}" $(out two) > "$tmp/two.log" 2>&1 || { cat "$tmp/two.log"; exit 1; }
grep -q "2 MPI ranks" "$tmp/two.log" || { echo "the 2-rank sweep's log does not name its decomposition"; cat "$tmp/two.log"; exit 1; }
(( $(grep -c "^stage /sweep/stage_0:" "$tmp/two.log") == 1 )) || { echo "the 2-rank sweep logs from more than one rank"; cat "$tmp/two.log"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/same_sweep.py" "$tmp/one.h5" "$tmp/two.h5" "sweep on 2 ranks against one process"
# Stopped after a few windows of its second stage, resumed on one process.
"${mpiexec[@]}" -np 2 "$repose" sweep "${sweep[@]}" $(out stop) > "$tmp/stop.log" 2>&1 &
pid=$!
# The signal goes to one rank only (as a batch system may deliver it): the other stops with it.
await grep -q "theta 18.000  window 1 " "$tmp/stop.log"
rank=$(pgrep -P $pid -f "repose sweep" | head -1)
[[ -n $rank ]] || { echo "no rank process under mpirun $pid"; cat "$tmp/stop.log"; exit 1; }
kill -USR1 "$rank"
set +e
wait $pid
rc=$?
set -e
[[ $rc -eq 138 ]] || { echo "SIGUSR1: exit $rc, not 138"; cat "$tmp/stop.log"; exit 1; }
(( $(grep -c "stopped by SIGUSR1" "$tmp/stop.log") == 1 )) || { echo "not one stop message"; cat "$tmp/stop.log"; exit 1; }
! grep -q "MPI_ABORT" "$tmp/stop.log" || { echo "a rank aborted the job instead of stopping with the others"; cat "$tmp/stop.log"; exit 1; }
"$repose" sweep "${sweep[@]}" $(out stop) --resume >> "$tmp/stop.log" 2>&1 || { cat "$tmp/stop.log"; exit 1; }
grep -q "and [0-9]* windows of the next" "$tmp/stop.log" || { echo "the resume did not continue within a stage"; cat "$tmp/stop.log"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/same_sweep.py" "$tmp/one.h5" "$tmp/stop.h5" "sweep stopped on 2 ranks, resumed on one process"
