#pragma once
// Multiple-tau correlation of sparse per-pair vectors: sum over pairs of f_ij(t0 + t) . f_ij(t0),
// a pair out of contact contributing zero (physics.md's F(t)). A sample is the list of contacts
// sorted by pair key; a correlation is a merge-join on keys. The lists are kept in the compact
// decimated store of analysis/MultipleTauSchedule.hpp (p + (L - 1)(p - p/m) lists), so every lag
// is the plain estimator over the origins its level sees.
// Memory: 20 bytes per stored contact, an 8-byte pair key and the total and normal force as
// 16-bit integers in units of the list's largest component / 32767 (each force is rounded by at
// most 1.5e-5 of the list's largest; the products are summed exactly in 64-bit integers and
// scaled in double precision: F(t) is exact to ~1e-5 of F(0)).
// Thinned levels (spec.thin > 1) keep the contacts whose pair key hashes to a multiple of `thin`
// (a fixed subsample of the pairs, independent of the forces) and are normalised by F(0) of the
// same subsample, so F(t) there is the ratio estimator over about 1/thin of the pairs.
// Under MPI each rank keeps the contacts of its share of the ids (a contact goes with its lower
// id; parallel/RankShare.hpp) with units agreed over the ranks, so the integer sums, added over
// the ranks, are those of one process: F(t) is the same to the last bit on any number of ranks.
#include <array>
#include <cstdint>
#include <vector>

#include "analysis/LagSums.hpp"
#include "analysis/MultipleTauSchedule.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"
#include "parallel/RankShare.hpp"

namespace repose {

class PairCorrelator {
 public:
  static constexpr int width = 6;  // total force (3), normal force (3)
  struct Sample {
    std::vector<std::uint64_t> key;
    std::vector<std::array<std::int16_t, width>> value;
    double unit[2] = {1, 1};  // force per integer step, total and normal part
    // keys sorted ascending; forces[c] = total force (3) then normal force (3) of contact c; the
    // units from the largest component on any rank of `ranks`.
    static Sample quantised(std::vector<std::uint64_t> keys, const std::vector<std::array<double, width>>& forces,
                            const RankGroup& ranks = {});
    std::size_t bytes() const { return key.size() * (sizeof(std::uint64_t) + sizeof(std::int16_t) * width) + sizeof(unit); }
  };

  // `share`: the ids whose contacts this rank keeps (default: all, one process).
  explicit PairCorrelator(const MultipleTauSpec& spec, const IdBlock& share = {})
      : schedule_(spec), share_(share), store_(std::size_t(schedule_.stored())), sums_(4, schedule_.slots()) {}

  void push(Sample s);
  const MultipleTauSchedule& schedule() const { return schedule_; }
  std::vector<long> lags() const;
  // Correlation of the total force (part 0) or the normal force (part 1), divided by its value
  // at lag 0, i.e. F(t) of physics.md.
  std::vector<double> normalised(int part) const;
  std::vector<double> origins() const;
  std::size_t bytes() const;
  // bytes() once every list of the store is held, each the mean size of those held so far.
  std::size_t bytes_when_full() const;
  // Whether a thinned level keeps the contact of this pair key.
  static bool keeps(std::uint64_t key, int thin);
  // Collective under MPI (every rank, before save() on rank 0): every rank's lists onto rank 0.
  void collect();
  void save(Hdf5File& out, const std::string& group) const;
  void load(const Hdf5Reader& in, const std::string& group);

 private:
  // Over the pairs in both lists (and, for thin > 1, kept by thinning).
  static std::int64_t dot(const Sample& a, const Sample& b, int part, int thin = 1);
  static Sample thinned(Sample s, int thin);
  bool thinned_slot(std::size_t k) const;
  // Index in store_ of level l's slot: level 0 first (p slots), then q per level.
  static std::size_t at(const StoreLayout& st, int l, int slot) { return l == 0 ? slot : st.p + std::size_t(l - 1) * st.q + slot; }

  MultipleTauSchedule schedule_;
  IdBlock share_;
  std::vector<Sample> store_;          // the compact store's lists
  LagSums sums_;                       // (part, level * p + slot), summed over the ranks; parts 2, 3:
                                       // lag 0 of the pairs thinned levels keep
  mutable std::vector<Sample> whole_;  // under MPI: collect()'s lists of every rank (on rank 0)
};

}  // namespace repose
