#pragma once
// Running Debian's LAMMPS (or LIGGGHTS) as the peer of a benchmark (tests/lammps/chute.in: the paper's model on
// a LAMMPS data file written by Repose), and reading back its timing and its dumps.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sched.h>
#include <unistd.h>
#include <sstream>
#include <string>

namespace repose::bench {

// Runs `command` with this thread's CPU affinity widened to every online CPU. With OMP_PROC_BIND
// set, Kokkos' OpenMP start pins the benchmark's main thread to one core, a child inherits that
// mask and mpirun --bind-to none keeps it: the peer's two ranks then shared one core and ran 25x
// slower (measured 2026-12-17).
inline int system_on_all_cpus(const std::string& command) {
  cpu_set_t mine, all;
  sched_getaffinity(0, sizeof(mine), &mine);
  CPU_ZERO(&all);
  for (long c = 0; c < sysconf(_SC_NPROCESSORS_ONLN); ++c) CPU_SET(c, &all);
  sched_setaffinity(0, sizeof(all), &all);
  const int rc = std::system(command.c_str());
  sched_setaffinity(0, sizeof(mine), &mine);
  return rc;
}

// `lmp ... -in input` on `ranks` MPI ranks of one OpenMP thread each, with `vars` ("-var NAME
// VALUE ..."), its log in `log`; exits the benchmark if LAMMPS fails.
inline void run_lammps(const std::string& lammps, const std::string& input, int ranks, const std::string& log,
                       const std::string& vars) {
  std::ostringstream cmd;
  cmd << "env -u OMP_PLACES -u OMP_PROC_BIND OMP_NUM_THREADS=1 "
      << "mpirun --allow-run-as-root --oversubscribe --bind-to none -np " << ranks << " " << lammps << " -log " << log
      << " -screen none " << vars << " -in " << input;
  if (system_on_all_cpus(cmd.str()) != 0) {
    std::fprintf(stderr, "peer run failed: %s\n", cmd.str().c_str());
    std::exit(1);
  }
}

// Particle-steps per second of the longest run in a LAMMPS (or LIGGGHTS) log ("Loop time of T on P
// procs for S steps"; a `run 0` that writes the final dump does not count).
inline double lammps_rate(const std::string& log, int n_flowing) {
  std::ifstream in(log);
  std::string line;
  const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps)");
  std::smatch m;
  double rate = 0;
  long longest = 0;
  while (std::getline(in, line))
    if (std::regex_search(line, m, loop) && std::stol(m[3]) > longest) {
      longest = std::stol(m[3]);
      rate = double(n_flowing) * longest / std::stod(m[1]);
    }
  return rate;
}

// A dump of `id x y z vx vy vz` (chute.in's format), keyed by LAMMPS id (= Repose gid + 1).
using LammpsDump = std::map<long, std::array<double, 6>>;
inline LammpsDump read_lammps_dump(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {}
  LammpsDump out;
  long id;
  std::array<double, 6> a;
  while (in >> id >> a[0] >> a[1] >> a[2] >> a[3] >> a[4] >> a[5]) out[id] = a;
  return out;
}

}  // namespace repose::bench
