#!/usr/bin/env bash
# The strong-scaling table of docs/scaling.md: the chute at N = 32000 and 160000, settled into a
# dense flowing pile once (saved under $dir), then timed on one process (plain engine, 1 and 2
# threads; the decomposed engine on one rank) and on 2 ranks of one thread.
#   scripts/bench_scaling.sh [build/openmp] [steps] [dir]
set -euo pipefail
build=${1:-build/openmp}
steps=${2:-500}
dir=${3:-/tmp/repose-scaling}
bench="$build/benchmarks/bench_scaling"
flags=(--oversubscribe --bind-to none)
[[ $(id -u) == 0 ]] && flags+=(--allow-run-as-root)
export OMP_PROC_BIND=false
mkdir -p "$dir"
for n in 32000 160000; do
  state="$dir/settled_$n.h5"
  [[ -e $state ]] || OMP_NUM_THREADS=2 mpirun "${flags[@]}" -np 1 "$bench" --n $n --steps 1 --warmup 0 --plain --settle 10000 --state "$state" > /dev/null
  run() { local ranks=$1; shift; mpirun "${flags[@]}" -np "$ranks" "$bench" --n $n --steps "$steps" --warmup "$steps" --state "$state" "$@"; }
  OMP_NUM_THREADS=1 run 1 --plain
  OMP_NUM_THREADS=1 run 1
  OMP_NUM_THREADS=2 run 1 --plain
  OMP_NUM_THREADS=1 run 2
done
