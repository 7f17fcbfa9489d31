#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds and runs a downstream project that
# uses find_package(Repose).   check_install.sh BUILD_DIR SOURCE_DIR KOKKOS_DIR
set -euo pipefail
build=$1; src=$2; kokkos=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix;$kokkos" -DCMAKE_CXX_COMPILER="${CXX_FOR_CONSUMER:-c++}" > "$tmp/configure.log" \
  || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/consumer" > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
OMP_PROC_BIND=false "$tmp/consumer/consumer"
