# Sourced by the analysis tests (test_NAME.sh SCRIPT_DIR): strict mode, $scripts, a scratch folder
# $tmp removed on exit, and `refused`.
set -euo pipefail
scripts=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# refused MESSAGE SCRIPT ARGS...: scripts/SCRIPT must exit non-zero and say MESSAGE.
refused() {
  local msg=$1 script=$2; shift 2
  if /usr/bin/python3 "$scripts/$script" "$@" > "$tmp/refused.log" 2>&1; then
    echo "accepted: $script $*"; exit 1
  fi
  grep -q "$msg" "$tmp/refused.log" || { echo "refused without '$msg': $script $*"; cat "$tmp/refused.log"; exit 1; }
}
