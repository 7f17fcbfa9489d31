#!/usr/bin/env bash
# README's first command: installs and builds what is missing, then runs the quick chute demo
# (the paper's model, 8000 flowing spheres, 10 tau; about two minutes on 2 cores) and plots it.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/build.sh openmp
mkdir -p out
./build/openmp/apps/repose run examples/quick_chute.toml "$@"
./build/openmp/apps/repose plot out/quick_chute.h5 --out out/plots
echo "demo done: out/quick_chute.h5 and out/plots/"
