#!/usr/bin/env bash
# ParaView really opens Repose's output: a short chute with particle frames and contact-network
# snapshots, its XDMF file read by pvpython (tests/paraview/open_xdmf.py).
#   test_paraview.sh REPOSE_BINARY PVPYTHON
set -euo pipefail
repose=$1 pvpython=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/run.toml" <<TOML
[scene]
lx = 8.0
ly = 5.0
n_flowing = 400
[run]
steps = 40000
thermo_every = 5000
[analysis]
network_every = 20000
[output]
file = "$tmp/run.h5"
snapshot_every = 10000
TOML
OMP_NUM_THREADS=2 OMP_PROC_BIND=false "$repose" run "$tmp/run.toml" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
[[ -s $tmp/run.xdmf ]] || { echo "no XDMF file written"; exit 1; }
"$pvpython" "$here/open_xdmf.py" "$tmp/run.xdmf" "$tmp/run.h5" 2>&1 | grep -v "^Skipping unrecognized" 
