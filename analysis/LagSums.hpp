#pragma once
// The host-side sums of a multiple-tau correlator: per component and (level, slot), the sum over
// origins of the item-summed correlation, and the number of origins.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/MultipleTauSchedule.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"

namespace repose {

class LagSums {
 public:
  LagSums(int components, int slots) : comps_(components), slots_(slots), sums_(std::size_t(components) * slots, 0.0), counts_(slots, 0) {}

  // Adds one origin at slot s; item_sums[c] is the correlation summed over items.
  template <class Get>
  void add(int s, Get item_sums) {
    ++counts_[s];
    for (int c = 0; c < comps_; ++c) sums_[std::size_t(c) * slots_ + s] += item_sums(c);
  }
  long count(int s) const { return counts_[s]; }
  double mean(int c, int s, int items) const { return sums_[std::size_t(c) * slots_ + s] / (double(counts_[s]) * items); }

  void save(Hdf5File& out, const std::string& g) const {
    out.write(g + "/sums", sums_, {hsize_t(sums_.size())});
    out.write(g + "/counts", std::vector<std::int64_t>(counts_.begin(), counts_.end()), {hsize_t(counts_.size())});
  }
  void load(const Hdf5Reader& in, const std::string& g) {
    const auto sums = in.doubles(g + "/sums");
    const auto counts = in.integers(g + "/counts");
    if (sums.size() != sums_.size() || counts.size() != counts_.size())
      throw std::runtime_error(in.path() + ": " + g + " was written with other correlator parameters");
    sums_ = sums;
    counts_.assign(counts.begin(), counts.end());
  }

 private:
  int comps_, slots_;
  std::vector<double> sums_;  // (component, level * p + slot)
  std::vector<long> counts_;  // origins per (level, slot)
};

}  // namespace repose
