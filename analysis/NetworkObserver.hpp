#pragma once
// Snapshots of the contact force network (pairs, normal forces, force vectors, branch
// midpoints) for pictures like the paper's Fig. 5: /analysis/network/step_<N>/...
#include <sstream>
#include <vector>

#include "analysis/ContactSnapshot.hpp"
#include "analysis/Observer.hpp"

namespace repose {

template <class Space>
class NetworkObserver final : public Observer<Space> {
 public:
  explicit NetworkObserver(int every) : every_(every) {}
  int every() const override { return every_; }
  std::string name() const override { return "network"; }
  std::string describe() const override {
    return "contact network snapshots every " + std::to_string(every_) + " steps";
  }

  void sample(const SampleView<Space>& s) override {
    const ContactSnapshot snap = ContactSnapshot::gather(s);
    Frame f;
    f.step = s.step;
    for (const auto& c : snap.contacts) {
      f.pairs.push_back(std::int64_t(c.key >> 32));
      f.pairs.push_back(std::int64_t(c.key & 0xffffffffu));
      f.fn.push_back(c.fn);
      for (int a = 0; a < 3; ++a) { f.force.push_back(c.force[a]); f.midpoint.push_back(c.midpoint[a]); }
    }
    pending_.push_back(std::move(f));
  }

  // Frames wait only until the next write, which precedes every checkpoint: nothing to save.
  void save(Hdf5File& out, const std::string& g) const override { out.write(g + "/pending_frames", std::vector<std::int64_t>{std::int64_t(pending_.size())}, {1}); }
  void load(const Hdf5Reader&, const std::string&) override {}

  // Frames are written once (the write after they were taken) and then dropped from memory.
  void write(Hdf5File& out) override {
    for (const Frame& f : pending_) {
      const std::string g = "/analysis/network/step_" + std::to_string(f.step);
      const hsize_t n = f.fn.size();
      out.write(g + "/pairs", f.pairs, {n, 2});
      out.write(g + "/normal_force", f.fn, {n});
      out.write(g + "/force", f.force, {n, 3});
      out.write(g + "/midpoint", f.midpoint, {n, 3});
    }
    pending_.clear();
  }

 private:
  struct Frame {
    long step = 0;
    std::vector<std::int64_t> pairs;
    std::vector<double> fn, force, midpoint;
  };
  int every_;
  std::vector<Frame> pending_;
};

}  // namespace repose
