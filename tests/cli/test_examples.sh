#!/usr/bin/env bash
# Every configuration in examples/ is valid: `repose run --check` (`repose sweep --check` for
# those with a [sweep] table) builds its scene and engine, passes the time-step check, says so and
# writes nothing; --check still refuses a time step above t_c/10 (exit 3) and a bad key (exit 2).
# Examples that start from another run's state (scene.kind = "state") are checked against a small
# checkpoint made here first.
#   test_examples.sh REPOSE_BINARY EXAMPLES_DIR
set -euo pipefail
repose=$1
examples=$2
tmp=$(mktemp -d)
state=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf "$tmp" "$state" "$log"' EXIT
export OMP_NUM_THREADS=1 OMP_PROC_BIND=false
printf '[scene]\nlx = 10.0\nly = 5.0\nn_flowing = 300\n[run]\nsteps = 100\nthermo_every = 50\n[analysis]\nenabled = false\n[output]\nfile = "%s/state.h5"\n' \
  "$state" > "$state/state.toml"
"$repose" run "$state/state.toml" > "$log" 2>&1 || { echo "the state for kind = 'state' examples was not made"; cat "$log"; exit 1; }
cd "$tmp"  # the examples write under out/: nothing may appear here
count=0
for f in "$examples"/*.toml; do
  cmd=run
  grep -q '^\[sweep\]' "$f" && cmd=sweep
  from_state=()
  grep -q '^kind = "state"' "$f" && from_state=(--set "scene.state_file=\"$state/state.h5.checkpoint\"")
  "$repose" $cmd "$f" --check "${from_state[@]}" > "$log" 2>&1 || { echo "$f: $cmd --check failed"; cat "$log"; exit 1; }
  grep -q "^check: $f: the configuration is valid; no step taken, nothing written$" "$log" || { echo "$f: no check line"; cat "$log"; exit 1; }
  grep -q "^engine: " "$log" || { echo "$f: the engine was not built"; cat "$log"; exit 1; }
  [[ -z $(ls -A "$tmp") ]] || { echo "$f: --check wrote $(ls -A "$tmp")"; exit 1; }
  count=$((count + 1))
done
(( count >= 10 )) || { echo "only $count examples found in $examples"; exit 1; }
set +e
"$repose" run "$examples/quick_chute.toml" --check --set run.dt=0.002 > "$log" 2>&1
rc=$?
set -e
[[ $rc -eq 3 ]] && grep -q "above t_c/10" "$log" || { echo "dt = 0.002: exit $rc, expected 3"; cat "$log"; exit 1; }
set +e
"$repose" run "$examples/quick_chute.toml" --check --set contact.mu_typo=0.3 > "$log" 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] || { echo "a bad key: exit $rc, expected 2"; cat "$log"; exit 1; }
[[ -z $(ls -A "$tmp") ]] || { echo "a refused check wrote $(ls -A "$tmp")"; exit 1; }
echo "examples ok: $count configurations checked"
