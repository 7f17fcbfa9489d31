# Sourced by the sweep cli tests, with $repose and $here set: makes $tmp (removed on exit), where
# the test writes its configuration, $tmp/sweep.toml.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$here/signal_when.sh"
export OMP_NUM_THREADS=2 OMP_PROC_BIND=false
# run LOG ARGS...: a sweep that must succeed, its log in $tmp/LOG.
run() { local log=$1; shift; "$repose" sweep "$tmp/sweep.toml" "$@" > "$tmp/$log" 2>&1 || { cat "$tmp/$log"; exit 1; }; }
# refused KEY ARGS...: a sweep that must fail naming 'sweep.KEY' and write no output.
refused() {
  local key=$1; shift
  if "$repose" sweep "$tmp/sweep.toml" "$@" --set output.file=\"$tmp/bad.h5\" > "$tmp/bad.log" 2>&1; then echo "accepted: $*"; exit 1; fi
  grep -q "'sweep.$key'" "$tmp/bad.log" && ! ls "$tmp" | grep -q "^bad.h5" || { echo "refusal of $*:"; cat "$tmp/bad.log"; exit 1; }
}
# killed_and_resumed REFERENCE.h5 STATUS WHAT ARGS...: the sweep of ARGS killed (SIGKILL) after its
# window 1, its --status showing the line STATUS, resumed: it must end as REFERENCE.h5 did.
killed_and_resumed() {
  local reference=$1 status=$2 what=$3; shift 3
  "$repose" sweep "$tmp/sweep.toml" "$@" --set output.file=\"$tmp/killed.h5\" > "$tmp/killed.log" 2>&1 &
  pid=$!
  signal_when "window 1 " "$tmp/killed.log" KILL
  [[ $rc -ne 0 ]] || { echo "$what: the sweep finished before the kill"; exit 1; }
  "$repose" sweep "$tmp/sweep.toml" "$@" --set output.file=\"$tmp/killed.h5\" --status > "$tmp/status" 2>&1
  grep -q "$status" "$tmp/status" || { cat "$tmp/status"; exit 1; }
  run resumed.log "$@" --set output.file=\"$tmp/killed.h5\" --resume
  grep -q "^resumed from .* after 0 stages and [0-9]* windows of the next" "$tmp/resumed.log" || { echo "$what: not resumed mid-stage"; head -3 "$tmp/resumed.log"; exit 1; }
  /usr/bin/python3 "$here/same_sweep.py" "$reference" "$tmp/killed.h5" "$what"
}
