#pragma once
// F(t), the distinct contact force-force time correlation of physics.md, pair-resolved, for the
// total contact force and its normal part. Contacts are gathered to the host at each sample and
// correlated there (analysis/PairCorrelator.hpp): the pairs entering and leaving contact make
// this a sparse problem that a merge on sorted pair keys solves in O(contacts) per lag.
// Cost per sample: one device-to-host copy of the contact rows, a sort, and about 2p merges.
// Under MPI each rank correlates the contacts whose lower id is in its id block: every rank lists
// the contacts its own rows hold and routes them there (parallel/RankShare.hpp).
#include <algorithm>
#include <array>
#include <sstream>
#include <vector>

#include "analysis/AnalysisSpec.hpp"
#include "analysis/ContactSnapshot.hpp"
#include "analysis/ItemIndex.hpp"
#include "analysis/Observer.hpp"
#include "analysis/PairCorrelator.hpp"

namespace repose {

template <class Space>
class ForceCorrelationObserver final : public Observer<Space> {
 public:
  ForceCorrelationObserver(const AnalysisSpec& spec, const SampleView<Space>& first, double dt, int n_flowing)
      : every_(spec.force_every), dt_sample_(spec.force_every * dt), n_flowing_(n_flowing),
        share_(IdBlock::of(flowing_ids(first.p), first.ranks)), corr_(spec.force, share_), starts_(block_starts(share_)) {}

  int every() const override { return every_; }
  // This rank's share: all of it on one process.
  std::size_t bytes_per_particle() const override { return n_flowing_ ? corr_.bytes_when_full() / n_flowing_ : 0; }
  std::string name() const override { return "force_correlation"; }
  bool needs_scene() const override { return false; }
  std::string describe() const override {
    std::ostringstream o;
    const auto& s = corr_.schedule().spec();
    o << "F(t) of the total and normal contact forces, pair-resolved, every " << every_ << " steps; multiple-tau p = "
      << s.points << ", m = " << s.combine << ", " << s.levels << " levels, decimated: " << corr_.schedule().stored()
      << " contact lists of 20 bytes per contact (host)" << corr_.schedule().thinning(dt_sample_, "pairs") << describe_share(share_);
    return o.str();
  }

  void sample(const SampleView<Space>& s) override {
    Kokkos::Profiling::pushRegion("repose::ForceCorrelationObserver");
    const std::vector<KeyedForces> mine = contacts(s);
    std::vector<std::uint64_t> keys;
    std::vector<std::array<double, PairCorrelator::width>> forces;
    keys.reserve(mine.size());
    forces.reserve(mine.size());
    for (const auto& c : mine) {
      keys.push_back(c.key);
      forces.push_back(c.forces);
    }
    corr_.push(PairCorrelator::Sample::quantised(std::move(keys), forces, share_.ranks));
    Kokkos::Profiling::popRegion();
  }

  const PairCorrelator& correlator() const { return corr_; }
  void collect() override { corr_.collect(); }
  void save(Hdf5File& out, const std::string& g) const override { corr_.save(out, g); }
  void load(const Hdf5Reader& in, const std::string& g) override { corr_.load(in, g); }

  void write(Hdf5File& out) override {
    std::vector<double> t;
    for (long lag : corr_.lags()) t.push_back(lag * dt_sample_);
    const hsize_t n = t.size();
    out.put("/analysis/force_correlation/lag_time", t, {n});
    out.put("/analysis/force_correlation/total", corr_.normalised(0), {n});
    out.put("/analysis/force_correlation/normal", corr_.normalised(1), {n});
    out.put("/analysis/force_correlation/origins", corr_.origins(), {n});
  }

 private:
  int every_;
  double dt_sample_;
  int n_flowing_;
  IdBlock share_;  // the ids whose contacts this rank correlates
  PairCorrelator corr_;
  std::vector<std::int64_t> starts_;  // every rank's first id (route_to_blocks)

  struct KeyedForces {
    std::uint64_t key;
    std::array<double, PairCorrelator::width> forces;  // total force on the lower id, then its normal part
  };

  // This rank's contacts of the sample, sorted by key: from a whole scene those whose lower id is
  // in its block; from a local view every contact its own rows hold, routed to the rank whose
  // block holds the lower id.
  std::vector<KeyedForces> contacts(const SampleView<Space>& s) const {
    const IdBlock share = share_;
    const bool whole = s.whole;
    const ContactSnapshot snap = ContactSnapshot::gather(s, [share, whole](std::int64_t lower) { return !whole || share.owns(lower); });
    std::vector<KeyedForces> out;
    out.reserve(snap.contacts.size());
    for (const auto& c : snap.contacts)
      out.push_back({c.key, {c.force[0], c.force[1], c.force[2], c.normal_force[0], c.normal_force[1], c.normal_force[2]}});
    if (whole) return out;
    out = route_to_blocks(out, [](const KeyedForces& c) { return std::int64_t(c.key >> 32); }, starts_, share_.ranks);
    std::sort(out.begin(), out.end(), [](const KeyedForces& a, const KeyedForces& b) { return a.key < b.key; });
    return out;
  }
};

}  // namespace repose
