#!/usr/bin/env bash
# Restarts through the `repose` program: a chute run killed with SIGKILL at random moments (three
# times) and resumed each time from its checkpoint ends with the same output as a run that was
# never stopped — particles, /thermo and every correlator bit for bit (profiles, summed with
# atomics, to 1e-12); so does one stopped by SIGTERM. A corrupt checkpoint and a changed physics key are refused with messages.
#   test_restart.sh REPOSE_BINARY
set -euo pipefail
repose=$1
tmp=$(mktemp -d)
source "$(dirname "$0")/signal_when.sh"
trap 'kill -9 $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
cat > "$tmp/run.toml" <<TOML
[scene]
lx = 8.0
ly = 5.0
n_flowing = 400
[run]
steps = 100000
thermo_every = 1000
checkpoint_every = 2000
[analysis]
correlate_every = 50
force_every = 50
pf_every = 500
profile_every = 500
[output]
file = "$tmp/run.h5"
TOML
export OMP_NUM_THREADS=2 OMP_PROC_BIND=false
"$repose" run "$tmp/run.toml" --set output.file=\"$tmp/straight.h5\" > "$tmp/straight.log" 2>&1

"$repose" run "$tmp/run.toml" > "$tmp/run.log" 2>&1 &
pid=$!
for kill in 1 2 3; do
  # The first checkpoint: wait for it however slow the machine is (the run itself gives up first).
  await test -e "$tmp/run.h5.checkpoint"
  sleep "0.$((RANDOM % 5 + 1))"
  kill -9 $pid
  wait $pid 2>/dev/null && { echo "the run finished before kill $kill; make it longer"; exit 1; }
  step=$(/usr/bin/python3 -c "import h5py,sys; print(h5py.File(sys.argv[1],'r')['engine/counters'][0])" "$tmp/run.h5.checkpoint")
  echo "kill -9 number $kill: the last checkpoint is intact, at step $step"
  "$repose" run "$tmp/run.toml" --resume >> "$tmp/run.log" 2>&1 &
  pid=$!
done
wait $pid || { echo "the last resume failed"; tail -5 "$tmp/run.log"; exit 1; }
# A kill may land while a resumed run is still starting (before it logs): at least the last resume
# must have logged.
[[ $(grep -c "resumed from" "$tmp/run.log") -ge 1 ]] || { echo "no resume logged"; exit 1; }

/usr/bin/python3 "$(dirname "$0")/same_outputs.py" "$tmp/straight.h5" "$tmp/run.h5"

# SIGTERM (with no periodic checkpoints): the run stops at its next thermo line with a checkpoint
# there, exit 128 + 15, a message that names the step and the resume command, its output so far as
# OUTPUT.partial and no OUTPUT; resumed, it ends with the uninterrupted run's output, bit for bit.
sig=(--set run.checkpoint_every=0 --set output.file=\"$tmp/sig.h5\")
"$repose" run "$tmp/run.toml" "${sig[@]}" > "$tmp/sig.log" 2>&1 &
pid=$!
signal_when "KE/N" "$tmp/sig.log" TERM
[[ $rc -eq 143 ]] || { echo "SIGTERM: exit $rc, not 143"; cat "$tmp/sig.log"; exit 1; }
grep "stopped by SIGTERM at step" "$tmp/sig.log"
grep -q -- "--resume\` continues bit for bit" "$tmp/sig.log" || { echo "no resume command in the message"; exit 1; }
[[ -e $tmp/sig.h5.checkpoint && -e $tmp/sig.h5.partial && ! -e $tmp/sig.h5 ]] || { echo "SIGTERM: wrong files"; ls "$tmp"; exit 1; }
"$repose" run "$tmp/run.toml" "${sig[@]}" --resume >> "$tmp/sig.log" 2>&1 || { tail -5 "$tmp/sig.log"; exit 1; }
[[ ! -e $tmp/sig.h5.partial ]] || { echo "the stopped attempt's partial output was left behind"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/same_outputs.py" "$tmp/straight.h5" "$tmp/sig.h5"

# A changed physics key is refused; so is a corrupt checkpoint (one flipped byte).
set +e
"$repose" run "$tmp/run.toml" --resume --set contact.mu=0.3 > "$tmp/bad.log" 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "differs from the one that wrote" "$tmp/bad.log" || { echo "changed key: exit $rc"; cat "$tmp/bad.log"; exit 1; }
/usr/bin/python3 - "$tmp/run.h5.checkpoint" <<'PY'
import sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
b[len(b) // 2] ^= 0x40
open(p, "wb").write(bytes(b))
PY
set +e
"$repose" run "$tmp/run.toml" --resume > "$tmp/corrupt.log" 2>&1
rc=$?
set -e
[[ $rc -ne 0 ]] && grep -q "run.h5.checkpoint" "$tmp/corrupt.log" || { echo "corrupt checkpoint: exit $rc"; cat "$tmp/corrupt.log"; exit 1; }
echo "restart ok"
