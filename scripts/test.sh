#!/usr/bin/env bash
# README's second command: installs and builds what is missing, then runs the whole test suite
# (every Kokkos test on Serial and OpenMP) through ctest, then the fuzz targets (tests/fuzz, with
# Debian's clang and libFuzzer): every stored case, and REPOSE_FUZZ_RUNS (default 60000) runs of
# fuzzing per target from a fixed seed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/build.sh openmp
ctest --preset openmp -j 1 --timeout 1500
cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DFUZZ_RUNS="${REPOSE_FUZZ_RUNS:-60000}" > build/configure-fuzz.log 2>&1 || { cat build/configure-fuzz.log; exit 1; }
cmake --build build/fuzz
ctest --test-dir build/fuzz --output-on-failure
