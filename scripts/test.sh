#!/usr/bin/env bash
# README's second command: installs and builds what is missing, then runs the whole test suite
# (every Kokkos test on Serial and OpenMP) through ctest.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/build.sh openmp
ctest --preset openmp -j 1 --timeout 1500
