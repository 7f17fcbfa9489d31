// The analysis stage's work shared out over the ranks (parallel/RankShare.hpp), under mpirun with
// 1, 2 and 4 ranks: the id blocks partition the ids in rank order; records routed to the blocks
// arrive each at the one rank that owns its id, none lost, in order; F(t)'s pair store, each rank
// holding its share, gives the one-process correlation bit for bit; the MSD and C(t) store gives
// it to reduction rounding; a checkpoint collected from the shared stores continues, on this
// number of ranks or on one process, to the same results.
#include <gtest/gtest.h>
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <array>
#include <limits>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "analysis/AnalysisSpec.hpp"
#include "analysis/DisplacementCorrelator.hpp"
#include "analysis/PairCorrelator.hpp"
#include "core/ExecutionSpaces.hpp"

namespace repose::test {

RankGroup world() {
  RankGroup g;
  g.comm = MPI_COMM_WORLD;
  MPI_Comm_rank(MPI_COMM_WORLD, &g.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g.size);
  return g;
}

// The same file name on every rank, written by rank 0 and read by all once it is closed.
std::string shared_path(const char* name) { return std::string(name) + "_" + std::to_string(world().size) + ".h5"; }

TEST(RankShare, BlocksPartitionTheIdsInRankOrder) {
  std::vector<std::int64_t> flowing;
  for (std::int64_t id = 40; id < 1500; id += 1 + id % 3) flowing.push_back(id);  // gaps: frozen ids
  const RankGroup g = world();
  const IdBlock mine = IdBlock::of(flowing, g);
  std::vector<std::int64_t> row{mine.lo, mine.hi, mine.first, mine.items, mine.total}, all(std::size_t(5 * g.size));
  MPI_Allgather(row.data(), 5, MPI_INT64_T, all.data(), 5, MPI_INT64_T, MPI_COMM_WORLD);
  std::int64_t items = 0;
  for (int r = 0; r < g.size; ++r) {
    const std::int64_t* b = &all[std::size_t(5 * r)];
    EXPECT_EQ(b[2], items) << "rank " << r << "'s items follow the previous rank's";
    items += b[3];
    EXPECT_EQ(b[4], std::int64_t(flowing.size()));
    if (r > 0) EXPECT_EQ(b[0], all[std::size_t(5 * (r - 1) + 1)]) << "rank " << r << "'s ids follow the previous rank's";
    EXPECT_LE(std::abs(b[3] - std::int64_t(flowing.size()) / g.size), 1) << "even shares";
  }
  EXPECT_EQ(items, std::int64_t(flowing.size()));
  for (std::size_t k = 0; k < flowing.size(); ++k)  // the flowing ids it owns are its items
    EXPECT_EQ(mine.owns(flowing[k]), long(k) >= mine.first && long(k) < mine.first + mine.items) << flowing[k];
  // Every id, flowing or not, has one owner.
  for (std::int64_t id = 0; id < 1600; ++id) {
    int owners = mine.owns(id);
    MPI_Allreduce(MPI_IN_PLACE, &owners, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    ASSERT_EQ(owners, 1) << "id " << id;
  }
  // Gathered to rank 0 in rank order, each rank's items make the whole list.
  const auto gathered = gather_to_root(std::vector<std::int64_t>(flowing.begin() + mine.first,
                                                                 flowing.begin() + mine.first + mine.items), g);
  if (g.rank == 0) EXPECT_EQ(gathered, flowing);
}

// T samples of contacts among ids 0..399 (the same on every rank): pairs enter and leave contact.
using PairSeries = std::vector<std::map<std::uint64_t, std::array<double, PairCorrelator::width>>>;
PairSeries pair_series(int samples) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss;
  std::vector<std::uint64_t> keys;
  for (int k = 0; k < 900; ++k) {
    const std::uint64_t a = rng() % 400, b = a + 1 + rng() % 60;
    keys.push_back(a << 32 | b);
  }
  std::vector<std::array<double, PairCorrelator::width>> f(keys.size());
  PairSeries out(static_cast<std::size_t>(samples));
  for (int t = 0; t < samples; ++t)
    for (std::size_t k = 0; k < keys.size(); ++k) {
      for (double& x : f[k]) x = 0.9 * x + 0.4 * gauss(rng);
      if ((t / 7 + k) % 3 != 0) out[std::size_t(t)][keys[k]] = f[k];
    }
  return out;
}

void push_share(PairCorrelator& c, const std::map<std::uint64_t, std::array<double, 6>>& row, const IdBlock& share) {
  std::vector<std::uint64_t> keys;
  std::vector<std::array<double, 6>> forces;
  for (const auto& [key, f] : row)
    if (share.owns(std::int64_t(key >> 32))) { keys.push_back(key); forces.push_back(f); }
  c.push(PairCorrelator::Sample::quantised(keys, forces, share.ranks));
}

void expect_same_pairs(const PairCorrelator& a, const PairCorrelator& b, const std::string& what) {
  EXPECT_EQ(a.lags(), b.lags()) << what;
  EXPECT_EQ(a.origins(), b.origins()) << what;
  for (int part = 0; part < 2; ++part) EXPECT_EQ(a.normalised(part), b.normalised(part)) << what << ", part " << part;
}

// Each rank holds a scattered, different set of ids (every id on exactly one rank, as particles
// are), with a payload that names the sender; after routing, each rank must hold exactly the
// records whose ids its block owns, each once, senders in rank order and each sender's records
// in the order it held them.
TEST(RankShare, RoutedRecordsReachTheOwnersOfTheirIds) {
  struct Record {
    std::int64_t id;
    int sender, position;
  };
  const RankGroup g = world();
  std::vector<std::int64_t> flowing;
  for (std::int64_t id = 10; id < 2000; id += 1 + id % 4) flowing.push_back(id);
  const IdBlock mine = IdBlock::of(flowing, g);
  const std::vector<std::int64_t> starts = block_starts(mine);
  ASSERT_EQ(int(starts.size()), g.size);
  EXPECT_EQ(starts[0], std::numeric_limits<std::int64_t>::min()) << "rank 0 takes every id below the others";
  std::mt19937_64 rng(7);
  std::vector<Record> held;
  for (std::int64_t id = 0; id < 2100; ++id)  // ids beyond the flowing ones too (frozen, say)
    if (int(rng() % std::uint64_t(g.size)) == g.rank) held.push_back({id, g.rank, int(held.size())});
  std::shuffle(held.begin(), held.end(), rng);
  for (std::size_t k = 0; k < held.size(); ++k) held[k].position = int(k);
  const std::vector<Record> got = route_to_blocks(held, [](const Record& r) { return r.id; }, starts, g);
  long expected = 0;
  for (std::int64_t id = 0; id < 2100; ++id) expected += mine.owns(id);
  EXPECT_EQ(long(got.size()), expected);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_TRUE(mine.owns(got[k].id)) << "id " << got[k].id << " on rank " << g.rank;
    if (k > 0 && got[k].sender == got[k - 1].sender) EXPECT_GT(got[k].position, got[k - 1].position) << "order kept";
    if (k > 0) EXPECT_GE(got[k].sender, got[k - 1].sender) << "senders in rank order";
  }
  std::vector<std::int64_t> ids;
  for (const auto& r : got) ids.push_back(r.id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "an id arrived twice";
}

TEST(RankShare, PairStoreSharedOutIsTheOneProcessStoreBitForBit) {
  const PairSeries s = pair_series(700);
  const MultipleTauSpec spec = AnalysisSpec{}.force;
  std::vector<std::int64_t> ids(400);
  for (int k = 0; k < 400; ++k) ids[std::size_t(k)] = k;
  const IdBlock share = IdBlock::of(ids, world()), whole = IdBlock::of(ids, RankGroup{});
  PairCorrelator one(spec), shared(spec, share);
  const std::size_t half = 333;
  for (std::size_t t = 0; t < half; ++t) { push_share(one, s[t], whole); push_share(shared, s[t], share); }
  const std::string path = shared_path("rank_share_pairs");
  shared.collect();
  if (share.ranks.rank == 0) { Hdf5File out(path); shared.save(out, "/c"); }
  MPI_Barrier(MPI_COMM_WORLD);
  PairCorrelator again(spec, share), alone(spec);  // resumed on these ranks, and on one process
  again.load(Hdf5Reader(path), "/c");
  alone.load(Hdf5Reader(path), "/c");
  for (std::size_t t = half; t < s.size(); ++t) {
    push_share(one, s[t], whole);
    push_share(shared, s[t], share);
    push_share(again, s[t], share);
    push_share(alone, s[t], whole);
  }
  ASSERT_GT(one.lags().size(), 15u);
  expect_same_pairs(one, shared, "shared out");
  expect_same_pairs(one, again, "resumed shared out");
  expect_same_pairs(one, alone, "resumed on one process");
  MPI_Barrier(MPI_COMM_WORLD);
  if (share.ranks.rank == 0) std::remove(path.c_str());
}

// Random walks of 301 items, one component: each rank pushes its block's rows.
using Store = DisplacementCorrelator<DefaultSpace>;
void push_rows(Store& c, const std::vector<std::vector<double>>& x, std::size_t t, const IdBlock& b) {
  Store::Signal d("d", b.items, 1), v("v", b.items, 1);
  auto dh = Kokkos::create_mirror_view(d);
  auto vh = Kokkos::create_mirror_view(v);
  for (int i = 0; i < b.items; ++i) {
    dh(i, 0) = x[t][std::size_t(b.first + i)];
    vh(i, 0) = x[t + 1][std::size_t(b.first + i)] - x[t][std::size_t(b.first + i)];
  }
  Kokkos::deep_copy(d, dh);
  Kokkos::deep_copy(v, vh);
  c.push(d, v);
}

void expect_close(const Store& a, const Store& b, const std::string& what) {
  ASSERT_EQ(a.msd_lags(), b.msd_lags()) << what;
  ASSERT_EQ(a.vacf_lags(), b.vacf_lags()) << what;
  const auto ma = a.msd(0), mb = b.msd(0), va = a.vacf(0), vb = b.vacf(0);
  for (std::size_t k = 0; k < ma.size(); ++k) EXPECT_NEAR(ma[k], mb[k], 1e-12 * std::abs(ma[k])) << what << " msd lag " << k;
  for (std::size_t k = 0; k < va.size(); ++k) EXPECT_NEAR(va[k], vb[k], 1e-12 * std::abs(va[0])) << what << " vacf lag " << k;
}

TEST(RankShare, DisplacementStoreSharedOutAgreesToReductionRounding) {
  const int items = 301, samples = 1200;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  std::vector<std::vector<double>> x(samples + 1, std::vector<double>(items, 0.0));
  for (int t = 1; t <= samples; ++t)
    for (int i = 0; i < items; ++i) x[std::size_t(t)][std::size_t(i)] = x[std::size_t(t - 1)][std::size_t(i)] + gauss(rng);
  std::vector<std::int64_t> ids(items);
  for (int k = 0; k < items; ++k) ids[std::size_t(k)] = 2 * k + 1;
  const IdBlock share = IdBlock::of(ids, world()), whole = IdBlock::whole(items);
  const MultipleTauSpec spec{8, 2, 8};
  Store one(spec, whole, 1, 1.0), shared(spec, share, 1, 1.0);
  const std::size_t half = 517;
  for (std::size_t t = 0; t < half; ++t) { push_rows(one, x, t, whole); push_rows(shared, x, t, share); }
  const std::string path = shared_path("rank_share_store");
  shared.collect();
  if (share.ranks.rank == 0) { Hdf5File out(path); shared.save(out, "/c"); }
  MPI_Barrier(MPI_COMM_WORLD);
  Store again(spec, share, 1, 1.0), alone(spec, whole, 1, 1.0);
  again.load(Hdf5Reader(path), "/c");
  alone.load(Hdf5Reader(path), "/c");
  for (std::size_t t = half; t < std::size_t(samples); ++t) {
    push_rows(one, x, t, whole);
    push_rows(shared, x, t, share);
    push_rows(again, x, t, share);
    push_rows(alone, x, t, whole);
  }
  ASSERT_GT(one.msd_lags().size(), 30u);
  expect_close(one, shared, "shared out");
  expect_close(one, again, "resumed shared out");
  expect_close(one, alone, "resumed on one process");
  MPI_Barrier(MPI_COMM_WORLD);
  if (share.ranks.rank == 0) std::remove(path.c_str());
}

}  // namespace repose::test
