// Repose against LAMMPS (Debian's lmp: gran/hooke/history, nve/sphere, fix gravity chute, fix freeze)
// from one configuration of the paper's chute: over 1000 steps the Repose-LAMMPS difference in
// positions and velocities must stay within a small factor of the difference between LAMMPS and
// LAMMPS started from the same state perturbed by 1e-14, so that only round-off and chaos
// separate the two codes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/LammpsData.hpp"

namespace repose::test {

struct State { double x[3], v[3]; };
using Snapshot = std::map<long, State>;  // keyed by LAMMPS id = gid + 1

Snapshot read_dump(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  Snapshot s;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {}
  long id;
  State st;
  while (in >> id >> st.x[0] >> st.x[1] >> st.x[2] >> st.v[0] >> st.v[1] >> st.v[2]) s[id] = st;
  return s;
}

Snapshot from_particles(const HostParticles& p) {
  Snapshot s;
  for (int i = 0; i < p.n; ++i) {
    if (p.flag(i) == Frozen) continue;
    State st;
    for (int d = 0; d < 3; ++d) { st.x[d] = p.x(i, d); st.v[d] = p.v(i, d); }
    s[p.gid(i) + 1] = st;
  }
  return s;
}

// Largest position and velocity differences (positions compared by minimum image in x, y).
std::pair<double, double> difference(const Snapshot& a, const Snapshot& b, const Box& box) {
  EXPECT_EQ(a.size(), b.size());
  double dx = 0, dv = 0;
  for (const auto& [id, sa] : a) {
    const auto it = b.find(id);
    if (it == b.end()) { ADD_FAILURE() << "id " << id << " missing"; continue; }
    for (int d = 0; d < 3; ++d) {
      double e = sa.x[d] - it->second.x[d];
      if (d < 2) e -= box.length(d) * std::round(e / box.length(d));
      dx = std::max(dx, std::fabs(e));
      dv = std::max(dv, std::fabs(sa.v[d] - it->second.v[d]));
    }
  }
  return {dx, dv};
}

Snapshot run_lammps(const std::string& data, const std::string& tag, double perturb, long steps, double floor) {
  const std::string dump = testing::TempDir() + "/lammps_" + tag + ".dump";
  std::ostringstream cmd;
  cmd << REPOSE_LAMMPS << " -log none -screen none -var data " << data << " -var steps " << steps
      << " -var theta 24 -var out " << dump << " -var perturb " << perturb << " -var floor " << floor << " -in " << REPOSE_LAMMPS_INPUT;
  EXPECT_EQ(std::system(cmd.str().c_str()), 0) << cmd.str();
  return read_dump(dump);
}

TEST(LammpsAgreement, FirstThousandStepsOfAFlowingChute) {
  // A flowing state with enduring contacts: the paper's box with 2000 spheres, 3 tau after release.
  ChuteSpec spec;
  spec.n_flowing = 2000;
  Scene scene = build_chute(spec);
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  s.gravity = {1.0, 24.0};
  {
    auto pre = make_engine<Kokkos::DefaultHostExecutionSpace>(s, scene.particles);
    pre->run(30000);
    scene.particles = pre->host_state();
    EXPECT_GT(pre->thermo().z_all, 0.5);  // really in contact
  }
  const std::string data = testing::TempDir() + "/chute.data";
  write_lammps_data(data, scene, scene.floor_z - 1.0, 60.0);
  const Scene start = read_lammps_data(data);  // both codes start from the file's numbers

  const long steps = 1000;
  auto engine = make_engine<Kokkos::DefaultHostExecutionSpace>(s, start.particles);
  engine->run(steps);
  const Snapshot repose = from_particles(engine->host_state());
  const Snapshot lammps = run_lammps(data, "exact", 0.0, steps, scene.floor_z);
  const Snapshot perturbed = run_lammps(data, "perturbed", 1e-14, steps, scene.floor_z);

  const auto [dx_rl, dv_rl] = difference(repose, lammps, s.box);
  const auto [dx_ll, dv_ll] = difference(lammps, perturbed, s.box);
  RecordProperty("repose_lammps_dx", std::to_string(dx_rl));
  RecordProperty("lammps_perturbed_dx", std::to_string(dx_ll));
  std::printf("max |dx|: Repose-LAMMPS %.3e, LAMMPS-LAMMPS(1e-14) %.3e\n", dx_rl, dx_ll);
  std::printf("max |dv|: Repose-LAMMPS %.3e, LAMMPS-LAMMPS(1e-14) %.3e\n", dv_rl, dv_ll);
  EXPECT_GT(dx_ll, 0.0);
  EXPECT_LT(dx_rl, 10.0 * dx_ll + 1e-13);
  EXPECT_LT(dv_rl, 10.0 * dv_ll + 1e-11);
}

}  // namespace repose::test
