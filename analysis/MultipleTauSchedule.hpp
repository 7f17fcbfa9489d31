#pragma once
// The bookkeeping of a multiple-tau correlator (Ramirez, Sukumaran, Vorselaars, Likhtman,
// J. Chem. Phys. 133, 154103 (2010)), independent of what is correlated and where it lives.
// Level 0 holds the last p samples; level l >= 1 holds the last p values of level l-1 combined m
// at a time (averaged, or decimated: the first of the m kept). A new value at level l is
// correlated with its p - 1 predecessors at slots j = 0 (level 0 only) or p/m (levels >= 1) up to
// p - 1, i.e. lags j m^l samples; the lags of consecutive levels then tile without overlap.
#include <stdexcept>
#include <string>
#include <vector>

namespace repose {

struct MultipleTauSpec {
  int points = 16;    // p: values kept per level
  int combine = 2;    // m: values of level l-1 per value of level l
  int levels = 10;    // L: longest lag (p - 1) m^(L-1) samples
  bool average = true;  // false: decimate (unbiased for diffusive signals, noisier)

  void validate(const std::string& where) const {
    if (points < 2 || combine < 2 || points % combine != 0)
      throw std::invalid_argument(where + ": points must be >= 2 and a multiple of combine (>= 2)");
    if (levels < 1 || levels > 40) throw std::invalid_argument(where + ": levels must be in [1, 40]");
  }
};

// One (level, slot) correlation to evaluate after a sample: the newest value of `level`, in ring
// position `now`, against the value in ring position `then`.
struct LagTask {
  int level, slot, now, then;
};

class MultipleTauSchedule {
 public:
  explicit MultipleTauSchedule(const MultipleTauSpec& s) : spec_(s), stride_(s.levels, 1) {
    for (int l = 1; l < s.levels; ++l) stride_[l] = stride_[l - 1] * s.combine;
  }
  const MultipleTauSpec& spec() const { return spec_; }
  long samples() const { return samples_; }

  // Number of levels that receive a value from sample number samples() (levels 0 .. fed-1).
  int levels_fed() const {
    int fed = 1;
    while (fed < spec_.levels && (samples_ + 1) % stride_[fed] == 0) ++fed;
    return fed;
  }
  // Ring position of value number k of a level.
  int ring(long k) const { return int(k % spec_.points); }
  // Values level l has received once sample number samples() has been pushed.
  long count_after(int l) const { return (samples_ + 1) / stride_[l]; }

  // The correlations to evaluate once the current sample has been pushed through `fed` levels.
  std::vector<LagTask> tasks(int fed) const {
    std::vector<LagTask> out;
    for (int l = 0; l < fed; ++l) {
      const long k = count_after(l) - 1;
      for (int j = first_slot(l); j < spec_.points && j <= k; ++j) out.push_back({l, j, ring(k), ring(k - j)});
    }
    return out;
  }
  void advance() { ++samples_; }
  void restore(long samples) { samples_ = samples; }  // from a checkpoint

  int first_slot(int l) const { return l == 0 ? 0 : spec_.points / spec_.combine; }
  long lag(int l, int j) const { return long(j) * stride_[l]; }
  long stride(int l) const { return stride_[l]; }
  int slots() const { return spec_.levels * spec_.points; }

 private:
  MultipleTauSpec spec_;
  std::vector<long> stride_;  // m^l
  long samples_ = 0;
};

}  // namespace repose
