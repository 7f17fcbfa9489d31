#!/usr/bin/env bash
# Configuring against a Kokkos without the backend asked for must fail at configure time with a
# message saying what was found and what to do.   refuses_missing_backend.sh SOURCE_DIR KOKKOS_DIR BACKEND
set -uo pipefail
src=$1; kokkos=$2; backend=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if cmake -S "$src" -B "$tmp" -G Ninja -DKokkos_DIR="$kokkos" -DREPOSE_REQUIRE_$backend=ON \
     -DREPOSE_ENABLE_TESTS=OFF -DREPOSE_ENABLE_BENCHMARKS=OFF > "$tmp/log" 2>&1; then
  echo "configure succeeded although Kokkos lacks $backend"; exit 1
fi
# CMake wraps long messages: compare with the lines joined.
flat=$(tr '\n' ' ' < "$tmp/log" | tr -s ' ')
for phrase in "REPOSE_REQUIRE_$backend=ON but the Kokkos found at" "has only the backends" "scripts/bootstrap.sh" \
              "Kokkos_ENABLE_$backend=ON"; do
  [[ $flat == *"$phrase"* ]] || { echo "message lacks: $phrase"; cat "$tmp/log"; exit 1; }
done
echo "refused as expected: ${flat#*CMake Error}" | cut -c1-400
