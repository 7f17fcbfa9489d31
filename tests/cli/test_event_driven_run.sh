#!/usr/bin/env bash
# The event-driven engine through the `repose` program: a rough inelastic gas (Walton, TC model)
# with the whole analysis stage; stopped halfway and resumed from its checkpoint, it ends with the
# output of the uninterrupted run, bit for bit (profiles to 1e-12); the energy ledger closes to
# round-off; bad engine keys are refused with exit 2 and the key named.
#   test_event_driven_run.sh REPOSE_BINARY
set -euo pipefail
repose=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/gas.toml" <<TOML
[scene]
kind = "gas"
cells = 5
phi = 0.2
seed = 4
[engine]
kind = "event_driven"
[collision]
restitution = 0.8
mu = 0.3
beta0 = 0.2
t_c = 1e-4
contact_window = 0.02
[gravity]
g = 0.0
[run]
dt = 1e-3
steps = 6000
thermo_every = 500
checkpoint_every = 1000
[analysis]
correlate_every = 10
force_every = 20
pf_every = 100
profile_every = 100
network_every = 1000
[output]
file = "$tmp/straight.h5"
TOML
"$repose" run "$tmp/gas.toml" > "$tmp/straight.log" 2>&1 || { cat "$tmp/straight.log"; exit 1; }
grep -q "engine: event-driven hard spheres" "$tmp/straight.log"
"$repose" run "$tmp/gas.toml" --set output.file=\"$tmp/split.h5\" --set run.steps=3000 > "$tmp/split.log" 2>&1
"$repose" run "$tmp/gas.toml" --set output.file=\"$tmp/split.h5\" --resume >> "$tmp/split.log" 2>&1
grep -q "resumed from" "$tmp/split.log"

/usr/bin/python3 "$(dirname "$0")/same_outputs.py" "$tmp/straight.h5" "$tmp/split.h5"
# The ledger column of the log: kinetic + dissipated is conserved to round-off.
worst=$(awk '/ledger/ { for (i = 1; i < NF; ++i) if ($i == "ledger") { v = $(i + 1); if (v < 0) v = -v; if (v > m) m = v } } END { print m + 0 }' "$tmp/straight.log")
/usr/bin/python3 -c "import sys; assert float(sys.argv[1]) < 1e-12, sys.argv[1]" "$worst"
echo "ledger residual at most $worst"

expect_refusal() {  # expect_refusal "what it must say" --set ...
  local what=$1; shift
  set +e
  "$repose" run "$tmp/gas.toml" --set output.file=\"$tmp/bad.h5\" "$@" > "$tmp/bad.log" 2>&1
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] && grep -q "$what" "$tmp/bad.log" || { echo "expected exit 2 with '$what', got $rc:"; cat "$tmp/bad.log"; exit 1; }
  [[ ! -e $tmp/bad.h5 ]] || { echo "an output was written"; exit 1; }
}
expect_refusal "scene.periodic_z\|periodic_z" --set engine.kind=\"soft\"
expect_refusal "collision.beta0\|beta0" --set collision.mu=0.0
expect_refusal "engine.kind\|kind" --set engine.kind=\"hard\"
expect_refusal "gravity" --set gravity.g=1.0
echo "event-driven runs: ok"
