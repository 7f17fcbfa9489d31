// Checkpoints: run 2N steps, or N steps, checkpoint, restore into a new engine and run N more —
// the same bits in every particle field and in the energy ledger. A corrupt or truncated
// checkpoint is refused with a message naming the file, and so is a dataset whose header claims
// more values than the file holds.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>

#include <sys/wait.h>
#include <unistd.h>

#include "Backends.hpp"
#include "core/AtomicFile.hpp"
#include "core/Checkpoint.hpp"
#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/Hdf5Reader.hpp"

namespace repose::test {

template <class Space>
class Checkpoints : public ::testing::Test {};
TYPED_TEST_SUITE(Checkpoints, Backends, BackendName);

struct Flowing {
  Scene scene;
  EngineSetup setup;
  Flowing() {
    ChuteSpec spec;
    spec.lx = 8; spec.ly = 5; spec.n_flowing = 300; spec.seed = 4;
    scene = build_chute(spec);
    setup.box = scene.box;
    setup.walls = scene.walls(setup.params);
    setup.gravity = {1.0, 24.0};
  }
};

void expect_same_bits(const HostParticles& a, const HostParticles& b) {
  ASSERT_EQ(a.n, b.n);
  std::map<std::int64_t, int> where;
  for (int i = 0; i < b.n; ++i) where[b.gid(i)] = i;
  int differing = 0;
  for (int i = 0; i < a.n; ++i) {
    const int j = where.at(a.gid(i));
    for (int d = 0; d < 3; ++d)
      for (const auto* f : {&a.x, &a.v, &a.omega, &a.f, &a.torque}) {
        const auto& g = f == &a.x ? b.x : f == &a.v ? b.v : f == &a.omega ? b.omega : f == &a.f ? b.f : b.torque;
        const double u = (*f)(i, d), w = g(j, d);
        differing += std::memcmp(&u, &w, sizeof u) != 0;
      }
    differing += a.image(i, 0) != b.image(j, 0) || a.image(i, 1) != b.image(j, 1);
  }
  EXPECT_EQ(differing, 0);
}

TYPED_TEST(Checkpoints, RestartContinuesBitForBit) {
  Flowing chute;
  const long settle = 40000, n = 6000;  // flowing contacts by then; several rebuilds and a sort per half
  auto straight = make_engine<TypeParam>(chute.setup, chute.scene.particles);
  straight->run(settle + 2 * n);

  auto first = make_engine<TypeParam>(chute.setup, chute.scene.particles);
  first->run(settle + n);
  const std::string path = ::testing::TempDir() + "repose_restart.h5";
  Checkpoint c;
  c.state = first->state();
  c.config = "test";
  ASSERT_GT(c.state.history_pairs.size() / 2, 200u) << "the test needs tangential springs";
  write_checkpoint(path, c);
  first.reset();

  const Checkpoint back = read_checkpoint(path);
  EXPECT_EQ(back.state.step, settle + n);
  auto resumed = restore_engine<TypeParam>(chute.setup, back.state);
  resumed->run(n);
  EXPECT_EQ(resumed->step(), straight->step());
  expect_same_bits(straight->host_state(), resumed->host_state());
  const Thermo a = straight->thermo(), b = resumed->thermo();
  EXPECT_EQ(std::memcmp(&a.diss_sliding, &b.diss_sliding, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.diss_normal, &b.diss_normal, sizeof(double)), 0);
  EXPECT_EQ(a.z_all, b.z_all);
  std::remove(path.c_str());
}

std::string expect_refused(const std::string& path) {
  try {
    read_checkpoint(path);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << path << " was accepted";
  return "";
}

TEST(CheckpointFile, CorruptOrTruncatedIsRefused) {
  Flowing chute;
  auto engine = make_engine<Kokkos::DefaultHostExecutionSpace>(chute.setup, chute.scene.particles);
  engine->run(100);
  const std::string path = ::testing::TempDir() + "repose_corrupt.h5";
  Checkpoint c;
  c.state = engine->state();
  write_checkpoint(path, c);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // One flipped bit in the middle of the data.
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  std::ofstream(path, std::ios::binary) << flipped;
  EXPECT_NE(expect_refused(path).find("corrupt"), std::string::npos);
  // Truncated to half.
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_refused(path);
  // Not a checkpoint at all.
  std::ofstream(path, std::ios::binary) << "hello";
  expect_refused(path);
  std::remove(path.c_str());
}

// A dataset whose (never written) storage claims 2^40 values: the reader refuses it by name
// instead of allocating 8 TiB, also while hashing the whole file (found by fuzz_checkpoint).
TEST(CheckpointFile, DatasetClaimingMoreThanTheFileHoldsIsRefused) {
  const std::string path = ::testing::TempDir() + "repose_huge_claim.h5";
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t huge = hsize_t(1) << 40, small = 3;
    const std::int64_t values[3] = {1, 2, 3};
    for (auto [name, dims] : {std::pair{"/huge", huge}, std::pair{"/small", small}}) {
      const hid_t space = H5Screate_simple(1, &dims, nullptr);
      const hid_t d = H5Dcreate2(f, name, H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (dims == small) H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
      H5Dclose(d);
      H5Sclose(space);
    }
    H5Fclose(f);
  }
  const Hdf5Reader in(path);
  EXPECT_EQ(in.integers("/small"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(in.shape("/huge"), std::vector<hsize_t>{hsize_t(1) << 40});
  for (const auto& read : {std::function<void()>([&] { in.integers("/huge"); }), std::function<void()>([&] { in.content_hash(); })}) {
    try {
      read();
      ADD_FAILURE() << "the 2^40-value dataset was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  std::remove(path.c_str());
}

// A writer killed mid-write (SIGKILL) leaves PATH.tmp.PID behind: the next write of PATH removes
// it, and keeps a temporary whose writer still runs.
TEST(AtomicFile, StaleTemporariesOfKilledWritersAreRemoved) {
  const std::string path = ::testing::TempDir() + "repose_atomic.txt";
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a process id that no longer runs
  const std::string stale = path + ".tmp." + std::to_string(child), live = path + ".tmp.1";
  std::ofstream(stale) << "half";
  std::ofstream(live) << "busy";
  write_atomically(path, [](const std::string& tmp) { std::ofstream(tmp) << "whole"; });
  EXPECT_FALSE(std::ifstream(stale).good());
  EXPECT_TRUE(std::ifstream(live).good());
  std::string text;
  std::ifstream(path) >> text;
  EXPECT_EQ(text, "whole");
  std::remove(live.c_str());
  std::remove(path.c_str());
}

}  // namespace repose::test
