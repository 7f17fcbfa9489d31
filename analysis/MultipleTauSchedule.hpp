#pragma once
// The bookkeeping of a multiple-tau correlator (Ramirez, Sukumaran, Vorselaars, Likhtman,
// J. Chem. Phys. 133, 154103 (2010)), independent of what is correlated and where it lives.
//
// Repose's stores decimate: level l holds every m^l-th sample, V_l[k] = S((k + 1) m^l - 1), the
// last sample of each group (so every level fed at a sample receives that very sample). A level
// correlates its newest value with the ones j = p/m .. p-1 values back (level 0: j = 0 .. p-1),
// i.e. lags j m^l; the lags of consecutive levels tile without overlap. Those with j < p/m are
// values of the level below (V_l[k - j] = V_(l-1)[k' - j m]), so a level >= 1 stores only its
// q = p - p/m older values: a value leaving a level's window is, when the next level is fed,
// exactly the one that level's window gains. p + (L - 1) q values in all, instead of p L.
#include <Kokkos_Macros.hpp>
#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace repose {

constexpr int max_tau_levels = 40;

struct MultipleTauSpec {
  int points = 16;  // p: values kept per level
  int combine = 2;  // m: samples of level l-1 per value of level l
  int levels = 10;  // L: longest lag (p - 1) m^(L-1) samples
  // Levels >= thin_level keep one item in `thin` (1: all): the long lags, whose few independent
  // origins already limit their precision, are averaged over a fixed subsample of the items (the
  // particles, or the contacts) for 1/thin of those levels' memory.
  int thin_level = 1;
  int thin = 1;

  bool thinned(int level) const { return thin > 1 && level >= thin_level; }
  // The first level that is thinned (levels when none is).
  int first_thinned() const { return thin > 1 ? std::min(thin_level, levels) : levels; }
  void validate(const std::string& where) const {
    if (points < 2 || combine < 2 || points % combine != 0)
      throw std::invalid_argument(where + ": points must be >= 2 and a multiple of combine (>= 2)");
    if (levels < 1 || levels > max_tau_levels) throw std::invalid_argument(where + ": levels must be in [1, 40]");
    if (thin < 1 || thin_level < 1) throw std::invalid_argument(where + ": thin and thin_level must be >= 1");
  }
};

// Where a compact store's values live at one sample (passed by value into kernels; namespace
// scope, as nvcc requires for lambda captures). Level 0 is a ring of p slots, level l >= 1 a ring
// of q slots.
struct StoreLayout {
  long newest[max_tau_levels];  // value number of each fed level's newest value
  int fed, p, m, q;

  // V_l[newest_l - j]: walks down to the level that stores it (sets l) and returns its slot.
  KOKKOS_INLINE_FUNCTION int find(int& l, long j) const {
    while (l > 0 && j < p / m) { j *= m; --l; }
    return l == 0 ? int((newest[0] - j) % p) : int((newest[l] - j) % q);
  }
  // Level 0's slot for the new sample; the value it held (p samples back) is carried up.
  KOKKOS_INLINE_FUNCTION int entry0() const { return int(newest[0] % p); }
  // Level l >= 1's slot for the value carried up from level l-1 (number newest_l - p/m). Early on
  // that number is negative: the value carried is not one yet, and no slot read is live.
  KOKKOS_INLINE_FUNCTION int entry(int l) const {
    const long k = newest[l] - p / m;
    return int(((k % q) + q) % q);
  }
};

class MultipleTauSchedule {
 public:
  explicit MultipleTauSchedule(const MultipleTauSpec& s) : spec_(s), stride_(s.levels, 1) {
    for (int l = 1; l < s.levels; ++l) stride_[l] = stride_[l - 1] * s.combine;
  }
  const MultipleTauSpec& spec() const { return spec_; }
  long samples() const { return samples_; }

  // The store's layout once sample number samples() has entered it.
  StoreLayout layout() const {
    StoreLayout st{};
    st.fed = 1;
    while (st.fed < spec_.levels && (samples_ + 1) % stride_[st.fed] == 0) ++st.fed;
    st.p = spec_.points;
    st.m = spec_.combine;
    st.q = spec_.points - spec_.points / spec_.combine;
    for (int l = 0; l < st.fed; ++l) st.newest[l] = (samples_ + 1) / stride_[l] - 1;
    return st;
  }
  // The (level, slot) correlations due at this sample: lags whose older end has been received.
  std::vector<std::pair<int, int>> due(const StoreLayout& st) const {
    std::vector<std::pair<int, int>> out;
    for (int l = 0; l < st.fed; ++l)
      for (int j = first_slot(l); j < st.p && j <= st.newest[l]; ++j) out.emplace_back(l, j);
    return out;
  }
  void advance() { ++samples_; }
  void restore(long samples) { samples_ = samples; }  // from a checkpoint

  int first_slot(int l) const { return l == 0 ? 0 : spec_.points / spec_.combine; }
  long lag(int l, int j) const { return long(j) * stride_[l]; }
  long stride(int l) const { return stride_[l]; }
  int slots() const { return spec_.levels * spec_.points; }
  // For the run log: which lags are thinned, e.g. "; lags >= 5.12 over 1 in 8 particles".
  std::string thinning(double dt_sample, const std::string& items) const {
    const int l = spec_.first_thinned();
    if (l >= spec_.levels) return "";
    std::ostringstream o;
    o << "; lags >= " << lag(l, first_slot(l)) * dt_sample << " over 1 in " << spec_.thin << " " << items;
    return o.str();
  }
  // Values the compact store keeps: p + (L - 1)(p - p/m).
  int stored() const { return spec_.points + (spec_.levels - 1) * (spec_.points - spec_.points / spec_.combine); }

 private:
  MultipleTauSpec spec_;
  std::vector<long> stride_;  // m^l
  long samples_ = 0;
};

}  // namespace repose
