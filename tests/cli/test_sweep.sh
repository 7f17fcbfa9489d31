#!/usr/bin/env bash
# `repose sweep` end to end on a small chute: theta lowered 24 -> 6 deg in steps of 6 until the
# flow stops, theta_r bracketed and bisected, theta raised from the pile at rest until it flows
# again; checks the log's gravity line (the first stage's), the bracket arithmetic, that every
# stopped stage ended below ke_stop and every bracket top still flowed, that theta_m >= theta_r
# (a pile restarts only above where it stopped), that the checkpoint's pile at rest is the one at
# the highest stopped angle, that a raise from that pile (sweep.raise_from) repeats the full
# sweep's raise, and that `repose plot` makes the sweep's
# figures, the tau_c fits (also against a given theta_r, over chosen stages), the table of the
# paper's observables stage by stage, and the stages' rheology table.
#   test_sweep.sh REPOSE_BINARY
set -euo pipefail
repose=$1
source "$(dirname "$0")/signal_when.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{ cat "$(dirname "$0")/small_sweep.toml"; printf '[output]\nfile = "%s"\n' "$tmp/sweep.h5"; } > "$tmp/sweep.toml"
export OMP_NUM_THREADS=2 OMP_PROC_BIND=false
"$repose" sweep "$tmp/sweep.toml" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
grep "theta_r in" "$tmp/log"
# --status reads the finished sweep's checkpoint: every stage, the phase, the brackets.
"$repose" sweep "$tmp/sweep.toml" --status > "$tmp/status" 2>&1 || { cat "$tmp/status"; exit 1; }
grep -q "^now: done" "$tmp/status" && grep -q "theta_r in \[10.500, 12.000\] deg" "$tmp/status" &&
  (( $(grep -c "^  stage [0-9]*: theta" "$tmp/status") == 11 )) || { echo "--status of the finished sweep:"; cat "$tmp/status"; exit 1; }
# /sweep_progress/rest holds the pile at rest at the highest angle at which a stage stopped (the
# last raise stage that stayed at rest, not one that crept to the window limit), and --status says so.
/usr/bin/python3 - "$tmp/sweep.h5" "$tmp/sweep.h5.checkpoint" "$tmp/status" <<'PY'
import sys, h5py, numpy as np
sw, ck = h5py.File(sys.argv[1], "r")["sweep"], h5py.File(sys.argv[2], "r")
def outcome(s):
    o = s.attrs["outcome"]
    return o.decode() if isinstance(o, bytes) else o
top = max(float(s.attrs["theta"]) for k, s in sw.items() if k.startswith("stage_") and outcome(s) == "stopped")
assert top > sw.attrs["theta_r_lo"], (top, sw.attrs["theta_r_lo"])
said = [l for l in open(sys.argv[3]) if l.startswith("pile at rest at theta")]
assert said and abs(float(said[0].split()[5]) - top) < 1e-9, (said, top)
rest = ck["sweep_progress/rest"]
flowing = rest["flag"][()] == 0
ke = 0.5 * (rest["mass"][()][flowing, None] * rest["v"][()][flowing] ** 2).sum() / flowing.sum()
assert ke < sw.attrs["ke_stop"], ke
print(f"rest group: the pile at {top} deg, KE/N {ke:.2e}")
PY
# The sweep sets theta itself: the log's gravity line shows the first stage's, not gravity.theta.
grep -q "gravity: g = 1 at theta = 24 deg" "$tmp/log" || { echo "log: wrong first-stage gravity line"; grep "gravity:" "$tmp/log"; exit 1; }
/usr/bin/python3 - "$tmp/sweep.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
sw = f["sweep"]
lo, hi = sw.attrs["theta_r_lo"], sw.attrs["theta_r_hi"]
mlo, mhi = sw.attrs["theta_m_lo"], sw.attrs["theta_m_hi"]
assert lo < hi and abs((hi - lo) - 6.0 / 2 ** 2) < 1e-9, (lo, hi)
assert mhi > mlo >= lo, (mlo, mhi, lo)
stages = {k: sw[k] for k in sw if k.startswith("stage_")}
def outcome(s):
    o = s.attrs["outcome"]
    return o.decode() if isinstance(o, bytes) else o
for name, s in stages.items():
    ke = s["thermo/ke_trans"][()]
    if outcome(s) == "stopped":
        assert ke[-1] < sw.attrs["ke_stop"], (name, ke[-1])
    assert "analysis/vacf/z" in s and "windows/w_0/analysis/msd/z" in s, name
at = {round(float(s.attrs["theta"]), 6): outcome(s) for s in stages.values() if s.attrs["theta"] <= hi + 1e-9}
assert at[round(float(lo), 6)] == "stopped" and at[round(float(hi), 6)] != "stopped", at
print("sweep ok:", len(stages), "stages; theta_r in", (lo, hi), "theta_m in", (mlo, mhi))
PY
"$repose" plot "$tmp/sweep.h5" --out "$tmp/plots" > "$tmp/plot.log" 2>&1 || { cat "$tmp/plot.log"; exit 1; }
for fig in sweep_kinetic_energy sweep_msd sweep_coordination sweep_vacf sweep_force_correlation sweep_force_distribution tau_c rheology; do
  [[ -s $tmp/plots/sweep_$fig.png && -s $tmp/plots/sweep_$fig.pdf ]] || { echo "missing figure $fig"; exit 1; }
done
grep -q "power law: gamma" "$tmp/plots/sweep_tau_c.txt" || { echo "no tau_c fit"; cat "$tmp/plots/sweep_tau_c.txt"; exit 1; }
# The per-stage table: a header and one line per stage, every line with the header's columns.
awk 'NR == 1 { n = NF - 1; next } NF != n { bad = 1 } END { exit bad || NR != 12 }' "$tmp/plots/sweep_stages.txt" ||
  { echo "stage table:"; cat "$tmp/plots/sweep_stages.txt"; exit 1; }
grep -q "^# mu(I) = mu_s" "$tmp/plots/sweep_rheology.txt" || { echo "no rheology table"; cat "$tmp/plots/sweep_rheology.txt"; exit 1; }
# tau_c against a given theta_r, fitted over the stages up to a given angle: the file lists every
# flowing stage above that theta_r and counts the stages fitted, as the stage outcomes say.
"$repose" plot "$tmp/sweep.h5" --out "$tmp/given" --theta-r 9 --fit-below 18 > "$tmp/given.log" 2>&1 || { cat "$tmp/given.log"; exit 1; }
/usr/bin/python3 - "$tmp/sweep.h5" "$tmp/given/sweep_tau_c.txt" <<'PY'
import sys, h5py
sw = h5py.File(sys.argv[1], "r")["sweep"]
text = open(sys.argv[2]).read().splitlines()
def outcome(s):
    o = s.attrs["outcome"]
    return o.decode() if isinstance(o, bytes) else o
flowing = sorted(float(s.attrs["theta"]) for k, s in sw.items() if k.startswith("stage_") and outcome(s) not in ("stopped", "started"))
above = [t for t in flowing if t > 9]
listed = sorted(float(l.split()[0]) for l in text[2:] if l[:1].isdigit())
assert text[0].startswith("theta_r = 9.0000 deg as given") and listed == above, (text, above)
fitted = sum(t <= 18 for t in above)
want = f"fits over the {fitted} stages at or below 18 deg" if fitted >= 3 else f"no fits: {fitted} stages to fit, 3 needed"
assert any(l.startswith(want) for l in text), (want, text)
print("tau_c against a given theta_r ok:", len(above), "stages listed,", fitted, "below 18 deg")
PY
# An angle must be a number of degrees (it reaches the plotting script through a shell).
for bad in "--theta-r 9;true" "--fit-below 100"; do
  if "$repose" plot "$tmp/sweep.h5" --out "$tmp/bad" $bad > "$tmp/bad.log" 2>&1 || ! grep -q "not in range" "$tmp/bad.log"; then
    echo "plot $bad:"; cat "$tmp/bad.log"; exit 1
  fi
done

# Killed three times (SIGKILL, SIGTERM, SIGKILL), each at a random moment after the running process
# has finished a window (every window is checkpointed), and resumed each time: the sweep ends with
# the uninterrupted sweep's output, bit for bit.
# (0 until the log exists: the background sweep's shell may not have opened it yet.)
windows_logged() { local n; n=$(grep -c "  window " "$tmp/killed.log" 2>/dev/null) || true; echo "${n:-0}"; }
more_windows_than() { (( $(windows_logged) > $1 )); }
# What --status says of the killed sweep is where its resume must begin.
expect_resume() {
  "$repose" sweep "$tmp/sweep.toml" --set output.file=\"$tmp/killed.h5\" --status > "$tmp/status" 2>&1 || { cat "$tmp/status"; exit 1; }
  local stages windows
  stages=$(sed -n 's/.*: \([0-9]*\) stages done$/\1/p' "$tmp/status")
  windows=$(sed -n 's/.* under way: \([0-9]*\) windows done.*/\1/p' "$tmp/status")
  echo "after $stages stages${windows:+ and $windows windows of the next}" >> "$tmp/expected"
}
"$repose" sweep "$tmp/sweep.toml" --set output.file=\"$tmp/killed.h5\" > "$tmp/killed.log" 2>&1 &
pid=$!
for kill in 1 2 3; do
  before=$(windows_logged)
  await more_windows_than "$before"
  sleep "$((RANDOM % 2)).$((RANDOM % 10))"
  if [[ $kill == 2 ]]; then  # the graceful stop: exit 128 + 15 with a message
    kill -TERM $pid
    set +e; wait $pid; rc=$?; set -e
    [[ $rc -eq 143 ]] || { echo "SIGTERM: exit $rc, not 143"; tail -3 "$tmp/killed.log"; exit 1; }
    grep -q "stopped by SIGTERM" "$tmp/killed.log" || { echo "no stop message"; tail -3 "$tmp/killed.log"; exit 1; }
  else
    kill -9 $pid 2>/dev/null || true
    wait $pid 2>/dev/null && { echo "the sweep finished before kill $kill; make it longer"; exit 1; }
  fi
  expect_resume
  "$repose" sweep "$tmp/sweep.toml" --set output.file=\"$tmp/killed.h5\" --resume >> "$tmp/killed.log" 2>&1 &
  pid=$!
done
# A fourth kill (SIGKILL) within the second bisection trial (10.5 deg, 6 windows), whose stage runs
# on a pipeline of its own made from the bracket's flowing top: its resume continues that trial.
await grep -q "theta 10.500  window 2 " "$tmp/killed.log"
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null && { echo "the sweep finished before the bisection kill; make it longer"; exit 1; }
expect_resume
# --preview writes the 5 completed stages as the output would hold them: the same data as the
# uninterrupted sweep's first 5 stages (bit for bit but the profiles), and `repose plot` draws it.
"$repose" sweep "$tmp/sweep.toml" --set output.file=\"$tmp/killed.h5\" --preview > "$tmp/preview.log" 2>&1 || { cat "$tmp/preview.log"; exit 1; }
/usr/bin/python3 - "$tmp/killed.h5.preview.h5" "$tmp/sweep.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
stages = sorted(k for k in a["sweep"] if k.startswith("stage_"))
assert stages == [f"stage_{k}" for k in range(5)], stages
assert np.array_equal(a["sweep/theta"][()], b["sweep/theta"][()][:5])
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) and n.startswith("sweep/stage_") else None)
for n in names:  # the depth profiles are summed with atomics: to 1e-12, as same_outputs.py
    x, y = a[n][()], b[n][()]
    assert (np.allclose(x, y, rtol=1e-12, atol=1e-14) if "profiles" in n else np.array_equal(x, y)), n
print(f"preview: {len(stages)} stages, {len(names)} datasets as in the uninterrupted sweep")
PY
"$repose" plot "$tmp/killed.h5.preview.h5" --out "$tmp/preview_plots" > "$tmp/preview_plot.log" 2>&1 || { cat "$tmp/preview_plot.log"; exit 1; }
[[ -s $tmp/preview_plots/killed.h5.preview_sweep_kinetic_energy.png ]] || { echo "no preview figure"; ls "$tmp/preview_plots"; exit 1; }
# One stage's file is not a sweep's output: repose plot says what to use instead.
set +e
"$repose" plot "$tmp/killed.h5.stage_0.h5" --out "$tmp/stage_plots" > "$tmp/stage_plot.log" 2>&1
rc=$?
set -e
[[ $rc -ne 0 ]] && grep -q -- "--preview" "$tmp/stage_plot.log" || { echo "plot of a stage file: exit $rc"; cat "$tmp/stage_plot.log"; exit 1; }
"$repose" sweep "$tmp/sweep.toml" --set output.file=\"$tmp/killed.h5\" --resume >> "$tmp/killed.log" 2>&1 &
pid=$!
# A fifth stop (SIGTERM) once the descent has stopped for good (10.5 deg, the bracket's bottom) and
# before the first raise stage ends: the checkpoint's pile at rest is then the one at theta_r_lo,
# kept for the raise_from test below.
await grep -q "stage /sweep/stage_5: theta 10.500 stopped" "$tmp/killed.log"
kill -TERM $pid
set +e; wait $pid; rc=$?; set -e
[[ $rc -eq 143 ]] || { echo "SIGTERM after the descent: exit $rc, not 143"; tail -3 "$tmp/killed.log"; exit 1; }
expect_resume
cp "$tmp/killed.h5.checkpoint" "$tmp/at_rest.checkpoint"
grep -q "^pile at rest at theta 10.500 deg" "$tmp/status" || { echo "--status after the descent:"; cat "$tmp/status"; exit 1; }
"$repose" sweep "$tmp/sweep.toml" --set output.file=\"$tmp/killed.h5\" --resume >> "$tmp/killed.log" 2>&1 || { echo "the last resume failed"; tail -5 "$tmp/killed.log"; exit 1; }
grep "resumed from" "$tmp/killed.log"
(( $(grep -c "resumed from" "$tmp/killed.log") == 5 )) || { echo "not five resumes logged"; exit 1; }
grep -q "windows of the next" "$tmp/killed.log" || { echo "no resume within a stage"; exit 1; }
grep "resumed from" "$tmp/killed.log" | sed -n 4p | grep -q "after 5 stages and [0-9]* windows of the next" ||
  { echo "the bisection kill did not resume within the trial"; exit 1; }
diff <(sed 's/.*checkpoint //' <(grep "resumed from" "$tmp/killed.log")) "$tmp/expected" ||
  { echo "--status did not say where the resumes began"; exit 1; }
ls "$tmp" | grep -q "\.w_[0-9]*\.h5$" && { echo "window files left behind"; ls "$tmp"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/same_outputs.py" "$tmp/sweep.h5" "$tmp/killed.h5" "identical to the uninterrupted sweep"

# sweep.raise_from: the raise alone, from the pile at rest at theta_r_lo that the checkpoint held
# between the descent and the first raise stage (the state the full sweep's raise started from), up to raise_max = 16.5 deg. Its two stages repeat the full
# sweep's first two raise stages: same angles and outcomes, and a first window whose mean KE/N
# agrees within 1% (not bit for bit: a state scene's first force evaluation re-truncates the
# springs of sliding contacts, docs/config.md).
rest=(--set scene.kind=\"state\" --set scene.state_file=\"$tmp/at_rest.checkpoint\" --set sweep.raise_max=16.5)
"$repose" sweep "$tmp/sweep.toml" "${rest[@]}" --set scene.state_group=\"/sweep_progress/rest\" --set sweep.raise_from=10.5 \
  --set output.file=\"$tmp/raise.h5\" > "$tmp/raise.log" 2>&1 || { cat "$tmp/raise.log"; exit 1; }
grep -q "raised from rest at 10.500 deg, at rest up to 16.500 deg" "$tmp/raise.log" || { tail -3 "$tmp/raise.log"; exit 1; }
grep -q "gravity: g = 1 at theta = 13.5 deg" "$tmp/raise.log" || { echo "raise_from: wrong first-stage gravity line"; exit 1; }
/usr/bin/python3 - "$tmp/raise.h5" "$tmp/sweep.h5" <<'PY'
import sys, h5py, numpy as np
raise_only, full = h5py.File(sys.argv[1], "r")["sweep"], h5py.File(sys.argv[2], "r")["sweep"]
theta, outcome = raise_only["theta"][()], raise_only["outcome"][()]
k = int(np.argmin(np.abs(full["theta"][()] - 13.5)))  # the full sweep's first raise stage
assert np.allclose(theta, [13.5, 16.5]) and np.allclose(full["theta"][k:k + 2], theta), (theta, full["theta"][()])
assert np.array_equal(outcome, full["outcome"][k:k + 2]), (outcome, full["outcome"][()])
assert raise_only.attrs["theta_r_hi"] == 0 and raise_only.attrs["theta_m_hi"] == 0
def first_window(s):  # the mean KE/N of the thermo rows within the stage's first window of 8000 steps
    step, ke = s["thermo/step"][()], s["thermo/ke_trans"][()]
    return ke[step - step[0] <= 8000].mean()
a, b = first_window(raise_only["stage_0"]), first_window(full[f"stage_{k}"])
assert abs(a / b - 1) < 0.01, (a, b)
print(f"raise_from: stages {theta} {outcome} as the full sweep's; first window KE/N {a:.4e} vs {b:.4e}")
PY
# A scene that is not at rest, and a raise_from with no room below raise_max, are refused
# before anything is written.
refused() {
  set +e; "$repose" sweep "$tmp/sweep.toml" "${rest[@]}" --set output.file=\"$tmp/bad.h5\" "$@" > "$tmp/bad.log" 2>&1; local rc=$?; set -e
  [[ $rc -ne 0 ]] && grep -q "'sweep.raise_from'\|key 'raise_from'" "$tmp/bad.log" && ! ls "$tmp" | grep -q "^bad.h5" ||
    { echo "raise_from $*: exit $rc"; cat "$tmp/bad.log"; ls "$tmp"; exit 1; }
}
refused --set scene.state_group=\"/sweep_progress/flowing\" --set sweep.raise_from=12
refused --set sweep.raise_from=15
