#!/usr/bin/env bash
# Configures and builds one preset (default: openmp) after making sure the dependencies are there.
#   scripts/build.sh [preset]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=${1:-openmp}
cd "$here"
if [[ $preset == cuda ]]; then bash scripts/bootstrap.sh --cuda; else bash scripts/bootstrap.sh; fi
# A user's own Kokkos (Kokkos_ROOT) overrides the cached one the presets point at.
extra=()
[[ -n ${Kokkos_ROOT:-} ]] && extra+=(-DKokkos_ROOT="$Kokkos_ROOT")
cmake --preset "$preset" "${extra[@]}" > "build/configure-$preset.log" 2>&1 || { cat "build/configure-$preset.log"; exit 1; }
cmake --build --preset "$preset" -j "$(nproc)"
