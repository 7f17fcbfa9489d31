#!/usr/bin/env bash
# Instructions executed per unit of work, counted by valgrind's callgrind, which unlike wall time
# does not vary from run to run on a shared machine (docs/performance.md, "Instructions counted").
# 1. Repose and LAMMPS on the same dense chute pile: each code runs the same data file for 10 and
#    210 steps on one thread; the difference per step and flowing sphere drops the start-up. Also
#    the contact kernel's part (Repose's ContactKernel; LAMMPS' pair compute and its wall fix).
# 2. The event-driven engine on bench_event_driven's elastic gas: instructions per collision.
# Each row also has the rate of a plain run (wall clock) and their product, instructions per second.
#   scripts/count_instructions.sh [build/openmp] [dir]     (about 10 minutes)
# The data file is bench_chute's (dir/bench_chute.data, written by `bench_chute --dir DIR`), made
# here if it is missing. Needs valgrind (apt-get install valgrind).
set -euo pipefail
build=${1:-build/openmp}
dir=${2:-/tmp/repose-instructions}
repo=$(cd "$(dirname "$0")/.." && pwd)
command -v valgrind > /dev/null || { echo "count_instructions: valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
mkdir -p "$dir"
data="$dir/bench_chute.data"
[[ -e $data ]] || OMP_NUM_THREADS=2 "$build/benchmarks/bench_chute" --n 8000 --liggghts "" --dir "$dir" > "$dir/bench_chute.txt"
# bench_chute writes the box from 1 below the backstop floor.
floor=$(awk '/zlo zhi/ {print $1 + 1}' "$data")
flowing=$(awk '$2 == 1 && NF >= 7 {n++} END {print n}' <(sed -n '/^Atoms/,/^Velocities/p' "$data"))
cat > "$dir/repose.toml" <<EOF
[scene]
kind = "lammps_data"
data_file = "$data"
floor_z = $floor
[contact]
model = "hooke"
kn = 2.0e5
gamma_n = 50.0
mu = 0.5
[gravity]
theta = 24.0
[run]
dt = 1.0e-4
thermo_every = 100000
[analysis]
enabled = false
[output]
file = "$dir/repose.h5"
EOF

# total and kernel instructions of one run: count_run NAME STEPS COMMAND...
count_run() {
  local name=$1 steps=$2; shift 2
  OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$dir/$name.$steps.cg" "$@" > /dev/null 2>&1
  callgrind_annotate "$dir/$name.$steps.cg" | awk '
    /PROGRAM TOTALS/ {gsub(",", "", $1); total = $1}
    /ContactKernel<.*operator\(\)|PairGranHookeHistory::compute|FixWallGran::post_force/ {gsub(",", "", $1); kernel += $1}
    END {print total, kernel + 0}'
}
lammps() {
  count_run lammps "$1" lmp -log none -screen none -var data "$data" -var steps "$1" -var theta 24 -var out "$dir/lammps.dump" \
    -var perturb 0 -var floor "$floor" -var skin 0.1 -in "$repo/tests/lammps/chute.in"
}
repose() { count_run "repose$2" "$1" "$build/apps/repose" run "$dir/repose.toml" --set run.steps="$1" $3; }

# particle-steps/s of a plain run of 2000 steps on one thread (wall clock, so noisy)
lammps_rate() {
  OMP_NUM_THREADS=1 lmp -log "$dir/lammps.log" -screen none -var data "$data" -var steps 2000 -var theta 24 -var out "$dir/lammps.dump" \
    -var perturb 0 -var floor "$floor" -var skin 0.1 -in "$repo/tests/lammps/chute.in"
  awk -v n="$flowing" '/Loop time of/ && $9 > 0 {r = n * $9 / $4} END {print r}' "$dir/lammps.log"
}
repose_rate() {
  OMP_NUM_THREADS=1 "$build/apps/repose" run "$dir/repose.toml" --set run.steps=2000 --set run.energy_ledger="$1" |
    sed -n 's/.*, \([0-9.e+-]*\) particle-steps\/s)$/\1/p'
}

printf '# %s flowing spheres, %s; instructions per particle-step over 200 steps (callgrind), one thread\n' "$flowing" "$(basename "$data")"
printf '%-34s %8s %15s %10s %12s %14s\n' code all contact-kernel vs-LAMMPS p-steps/s instructions/s
per_step() { awk -v a="$1" -v b="$2" -v n="$flowing" 'BEGIN {split(a, x, " "); split(b, y, " "); printf "%.0f %.0f", (y[1] - x[1]) / 200 / n, (y[2] - x[2]) / 200 / n}'; }
row() { awk -v name="$1" -v all="$2" -v k="$3" -v ref="$4" -v rate="$5" 'BEGIN {printf "%-34s %8d %15d %10.2f %12.3g %14.3g\n", name, all, k, all / ref, rate, all * rate}'; }
read -r l_all l_kernel <<< "$(per_step "$(lammps 10)" "$(lammps 210)")"
row "LAMMPS (1 rank)" "$l_all" "$l_kernel" "$l_all" "$(lammps_rate)"
for ledger in true false; do
  read -r r_all r_kernel <<< "$(per_step "$(repose 10 "_$ledger" "--set run.energy_ledger=$ledger")" \
                                         "$(repose 210 "_$ledger" "--set run.energy_ledger=$ledger")")"
  row "Repose (1 thread, ledger $ledger)" "$r_all" "$r_kernel" "$l_all" "$(repose_rate $ledger)"
done

# The event-driven engine (bench_event_driven's elastic gas): instructions per collision over the
# collisions between a run of X and one of 3X, and the rate of a plain run of 2e6 collisions.
printf '\n# event-driven gas, one core: instructions per collision over 2X collisions (callgrind)\n'
printf '%-8s %5s %15s %14s %14s\n' N phi instructions collisions/s instructions/s
gas_run() {  # gas_run CELLS PHI COLLISIONS: total instructions
  valgrind --tool=callgrind --callgrind-out-file="$dir/gas.cg" "$build/benchmarks/bench_event_driven" --cells "$1" --phi "$2" \
    --collisions "$3" > /dev/null 2>&1
  callgrind_annotate "$dir/gas.cg" | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}'
}
for cells in 8 30; do
  x=$([[ $cells == 8 ]] && echo 100000 || echo 200000)  # the larger gas melts for 4e5 collisions first
  for phi in 0.3 0.1; do
    a=$(OMP_NUM_THREADS=1 gas_run $cells $phi $x)
    b=$(OMP_NUM_THREADS=1 gas_run $cells $phi $((3 * x)))
    line=$(OMP_NUM_THREADS=1 "$build/benchmarks/bench_event_driven" --cells $cells --phi $phi --collisions 2e6 2> /dev/null | grep '^N')
    awk -v a="$a" -v b="$b" -v x="$x" -v line="$line" 'BEGIN {
      split(line, f, " +"); per = (b - a) / (2 * x);
      printf "%-8s %5s %15.0f %14.3g %14.3g\n", f[2], f[4], per, f[11], per * f[11]}'
  done
done
