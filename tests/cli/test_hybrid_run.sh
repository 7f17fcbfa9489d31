#!/usr/bin/env bash
# The hybrid through the `repose` program:
# - a dilute gas between walls started soft switches to hard spheres (z below z_to_hard);
# - a gas poured onto the rough base, started event-driven, switches to soft spheres when the
#   collision rate times the soft contact time passes z_to_hard (it becomes a pile); stopped in
#   its hard phase and resumed, it switches at the same step and ends bit for bit the same;
# - a strongly inelastic gas without the TC model collapses: the interval is redone soft;
# every switch is logged with its reason, /thermo/hard records the phases, the ledger stays closed.
#   test_hybrid_run.sh REPOSE_BINARY
set -euo pipefail
repose=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=2 OMP_PROC_BIND=false
phases() {  # phases FILE: the sequence of engine phases in /thermo/hard, e.g. "1 0"
  /usr/bin/python3 -c "
import sys, h5py, itertools
h = h5py.File(sys.argv[1], 'r')['thermo/hard'][()]
print(' '.join(str(int(k)) for k, _ in itertools.groupby(h)))" "$1"
}

# 1. Soft to hard.
cat > "$tmp/dilute.toml" <<TOML
[scene]
kind = "gas"
cells = 4
phi = 0.05
periodic_z = false
[engine]
kind = "hybrid"
[hybrid]
check_every = 200
[contact]
friction = false
[gravity]
g = 0.0
[run]
steps = 4000
thermo_every = 200
[analysis]
enabled = false
[output]
file = "$tmp/dilute.h5"
TOML
"$repose" run "$tmp/dilute.toml" > "$tmp/dilute.log" 2>&1 || { cat "$tmp/dilute.log"; exit 1; }
grep -q "soft to hard: z = .* below hybrid.z_to_hard" "$tmp/dilute.log" || { cat "$tmp/dilute.log"; exit 1; }
[[ $(phases "$tmp/dilute.h5") == "0 1" ]] || { echo "dilute phases: $(phases "$tmp/dilute.h5")"; exit 1; }

# 2. Hard to soft, and a resume across the switch.
cat > "$tmp/pour.toml" <<TOML
[scene]
lx = 8.0
ly = 5.0
n_flowing = 200
fill_spacing = 2.0
initial_speed = 0.5
[engine]
kind = "hybrid"
[hybrid]
start = "event_driven"
check_every = 1000
[gravity]
theta = 0.0
[run]
steps = 120000
thermo_every = 2000
checkpoint_every = 10000
[analysis]
correlate_every = 100
force_every = 200
pf_every = 1000
profile_every = 1000
[output]
file = "$tmp/pour.h5"
TOML
"$repose" run "$tmp/pour.toml" > "$tmp/pour.log" 2>&1 || { cat "$tmp/pour.log"; exit 1; }
grep -q "hard to soft: collision rate .* above hybrid.z_to_soft" "$tmp/pour.log" || { cat "$tmp/pour.log"; exit 1; }
[[ $(phases "$tmp/pour.h5") == "1 0" ]] || { echo "pour phases: $(phases "$tmp/pour.h5")"; exit 1; }
switch=$(grep -o "hybrid, step [0-9]*: hard to soft" "$tmp/pour.log" | grep -o "[0-9]*")
"$repose" run "$tmp/pour.toml" --set output.file=\"$tmp/split.h5\" --set run.steps=40000 > "$tmp/split.log" 2>&1
"$repose" run "$tmp/pour.toml" --set output.file=\"$tmp/split.h5\" --resume >> "$tmp/split.log" 2>&1
grep -q "hybrid, step $switch: hard to soft" "$tmp/split.log" || { echo "the resumed run did not switch at step $switch"; cat "$tmp/split.log"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/same_outputs.py" "$tmp/pour.h5" "$tmp/split.h5" "identical after a resume in the hard phase (the switch at the same step)"

# 3. Inelastic collapse: redone soft.
cat > "$tmp/collapse.toml" <<TOML
[scene]
kind = "gas"
cells = 8
phi = 0.2
periodic_z = false
seed = 5
[engine]
kind = "hybrid"
[hybrid]
start = "event_driven"
check_every = 500
[contact]
restitution = 0.3
friction = false
[collision]
t_c = 0.0
[gravity]
g = 0.0
[run]
steps = 140000
thermo_every = 2000
[analysis]
enabled = false
[output]
file = "$tmp/collapse.h5"
TOML
"$repose" run "$tmp/collapse.toml" > "$tmp/collapse.log" 2>&1 || { cat "$tmp/collapse.log"; exit 1; }
grep -q "hard to soft: inelastic collapse" "$tmp/collapse.log" || { tail "$tmp/collapse.log"; exit 1; }
[[ $(phases "$tmp/collapse.h5" | cut -c1-3) == "1 0" ]] || { echo "collapse phases: $(phases "$tmp/collapse.h5")"; exit 1; }
/usr/bin/python3 - "$tmp/collapse.h5" "$tmp/pour.h5" <<'PY'
import sys, h5py, numpy as np
for path in sys.argv[1:]:
    t = h5py.File(path, "r")["thermo"]
    e = sum(t[k][()] for k in ["ke_trans", "ke_rot", "pe_grav", "elastic", "diss_normal", "diss_tangential", "diss_sliding"])
    drift = np.abs(e - e[0]).max() / abs(e[0])
    assert drift < 1e-3, (path, drift)
    print(f"{path.split('/')[-1]}: ledger closed to {drift:.1e} of the initial energy across the switches")
PY
echo "hybrid runs: ok"
