#!/usr/bin/env bash
# Configures and builds one preset (default: openmp) after making sure the dependencies are there.
#   scripts/build.sh [preset]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=${1:-openmp}
cd "$here"
if [[ $preset == cuda ]]; then bash scripts/bootstrap.sh --cuda; else bash scripts/bootstrap.sh; fi
# The Kokkos that bootstrap provided (the user's Kokkos_ROOT, or the cache, wherever REPOSE_CACHE
# put it) overrides the default cache path written in the presets.
source build/kokkos.env
extra=(-DKokkos_ROOT="$REPOSE_KOKKOS_OPENMP")
if [[ $preset == cuda ]]; then
  if [[ -z ${REPOSE_KOKKOS_CUDA:-} ]]; then echo "build.sh: no CUDA Kokkos (is nvcc installed?)"; exit 1; fi
  extra=(-DKokkos_ROOT="$REPOSE_KOKKOS_CUDA" -DCMAKE_CXX_COMPILER="$REPOSE_KOKKOS_CUDA/bin/nvcc_wrapper")
fi
cmake --preset "$preset" "${extra[@]}" > "build/configure-$preset.log" 2>&1 || { cat "build/configure-$preset.log"; exit 1; }
cmake --build --preset "$preset" -j "$(nproc)"
