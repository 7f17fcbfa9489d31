# Sourced by the cli tests.
# await COMMAND...: polls every 0.05 s until COMMAND succeeds or the background job $pid has
# ended, however loaded the machine is (ctest's timeout bounds the wait; a fixed number of polls
# let a kill land too early on a busy machine).
await() { while ! "$@" && kill -0 "$pid" 2>/dev/null; do sleep 0.05; done; }
# signal_when PATTERN LOG SIGNAL: awaits PATTERN in LOG, sends the job SIGNAL, waits for it to end
# and puts its exit status in $rc.
signal_when() {
  await grep -q "$1" "$2"
  kill "-$3" "$pid"
  set +e
  wait "$pid"
  rc=$?
  set -e
}
