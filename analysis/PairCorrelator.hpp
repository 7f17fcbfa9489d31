#pragma once
// Multiple-tau correlation of sparse per-pair vectors: sum over pairs of f_ij(t0 + t) . f_ij(t0),
// a pair out of contact contributing zero (physics.md's F(t)). A sample is the list of contacts
// sorted by pair key; a block average of m samples is their merged sum over m (absent = 0, so
// the average is exact in that convention); a correlation is a merge-join on keys. Host memory:
// each stored sample costs 32 bytes per contact (forces in single precision, sums in double),
// and levels x points samples are kept.
#include <array>
#include <cstdint>
#include <vector>

#include "analysis/LagSums.hpp"
#include "analysis/MultipleTauSchedule.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"

namespace repose {

class PairCorrelator {
 public:
  static constexpr int width = 6;  // total force (3), normal force (3)
  struct Sample {
    std::vector<std::uint64_t> key;
    std::vector<std::array<float, width>> value;
    std::size_t bytes() const { return key.size() * (sizeof(std::uint64_t) + sizeof(float) * width); }
  };

  explicit PairCorrelator(const MultipleTauSpec& spec)
      : schedule_(spec), ring_(std::size_t(spec.levels) * spec.points), pending_(spec.levels),
        sums_(2, schedule_.slots()) {}

  void push(Sample s);
  const MultipleTauSchedule& schedule() const { return schedule_; }
  std::vector<long> lags() const;
  // Correlation of the total force (part 0) or the normal force (part 1), divided by its value
  // at lag 0, i.e. F(t) of physics.md.
  std::vector<double> normalised(int part) const;
  std::vector<double> origins() const;
  std::size_t bytes() const;
  void save(Hdf5File& out, const std::string& group) const;
  void load(const Hdf5Reader& in, const std::string& group);

 private:
  static double dot(const Sample& a, const Sample& b, int part);
  static void accumulate(Sample& into, const Sample& add);

  MultipleTauSchedule schedule_;
  std::vector<Sample> ring_;     // (level, ring slot)
  std::vector<Sample> pending_;  // per level: the running sum (or first) of the group of m
  LagSums sums_;                 // (part, level * p + slot)
};

}  // namespace repose
