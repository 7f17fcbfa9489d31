# Sourced by the cli tests. signal_when PATTERN LOG SIGNAL: waits (10 minutes at most) until LOG
# matches PATTERN or the background job $pid has ended, sends it SIGNAL, waits for it to end and
# puts its exit status in $rc.
signal_when() {
  for _ in $(seq 12000); do grep -q "$1" "$2" && break; kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
  kill "-$3" "$pid"
  set +e
  wait "$pid"
  rc=$?
  set -e
}
