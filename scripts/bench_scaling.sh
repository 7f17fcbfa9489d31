#!/usr/bin/env bash
# The strong-scaling table of docs/scaling.md: the chute at N = 32000 and 160000 on one process
# (plain engine, and the decomposed engine on one rank) and on 1 x 2 threads and 2 x 1 ranks.
#   scripts/bench_scaling.sh [build/openmp] [steps]
set -euo pipefail
build=${1:-build/openmp}
steps=${2:-500}
bench="$build/benchmarks/bench_scaling"
flags=(--oversubscribe)
[[ $(id -u) == 0 ]] && flags+=(--allow-run-as-root)
export OMP_PROC_BIND=false
for n in 32000 160000; do
  OMP_NUM_THREADS=1 mpirun "${flags[@]}" -np 1 "$bench" --n $n --steps "$steps" --warmup "$steps" --plain
  OMP_NUM_THREADS=1 mpirun "${flags[@]}" -np 1 "$bench" --n $n --steps "$steps" --warmup "$steps"
  OMP_NUM_THREADS=2 mpirun "${flags[@]}" -np 1 "$bench" --n $n --steps "$steps" --warmup "$steps" --plain
  OMP_NUM_THREADS=1 mpirun "${flags[@]}" -np 2 "$bench" --n $n --steps "$steps" --warmup "$steps"
done
