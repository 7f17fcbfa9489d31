#pragma once
// Snapshots of the contact force network (pairs, normal forces, force vectors, branch
// midpoints) for pictures like the paper's Fig. 5: /analysis/network/step_<N>/... They stay in
// memory (and in checkpoints) for the whole run: take them sparingly (network_every).
#include <array>
#include <sstream>
#include <utility>
#include <vector>

#include "analysis/ContactSnapshot.hpp"
#include "analysis/Observer.hpp"

namespace repose {

template <class Space>
class NetworkObserver final : public Observer<Space> {
 public:
  NetworkObserver(int every, double dt) : every_(every), dt_(dt) {}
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
      for (int e = 0; e < 2; ++e)
        for (int a = 0; a < 3; ++a) f.ends.push_back(c.ends[e][a]);
    }
    frames_.push_back(std::move(f));
  }

  // Every frame so far: a resumed run writes a new output file, which must hold them all too.
  void save(Hdf5File& out, const std::string& g) const override {
    std::vector<std::int64_t> steps;
    for (const Frame& f : frames_) {
      steps.push_back(f.step);
      const std::string h = g + "/step_" + std::to_string(f.step);
      out.write(h + "/pairs", f.pairs, {f.pairs.size()});
      for (const auto& [name, v] : values(f)) out.write(h + "/" + name, *v, {v->size()});
    }
    out.write(g + "/steps", steps, {steps.size()});
  }
  void load(const Hdf5Reader& in, const std::string& g) override {
    frames_.clear();
    for (std::int64_t step : in.integers(g + "/steps")) {
      Frame f;
      f.step = step;
      const std::string h = g + "/step_" + std::to_string(step);
      f.pairs = in.integers(h + "/pairs");
      for (auto& [name, v] : values(f)) *v = in.doubles(h + "/" + name);
      frames_.push_back(std::move(f));
    }
    written_ = 0;
  }

  // Frames are written once, at the write after they were taken.
  void write(Hdf5File& out) override {
    for (; written_ < frames_.size(); ++written_) {
      const Frame& f = frames_[written_];
      const std::string g = "/analysis/network/step_" + std::to_string(f.step);
      const hsize_t n = f.fn.size();
      out.write(g + "/pairs", f.pairs, {n, 2});
      out.write(g + "/normal_force", f.fn, {n});
      out.write(g + "/force", f.force, {n, 3});
      out.write(g + "/midpoint", f.midpoint, {n, 3});
      out.write(g + "/endpoints", f.ends, {2 * n, 3});
      std::vector<std::int64_t> lines(2 * n);
      for (std::size_t k = 0; k < lines.size(); ++k) lines[k] = std::int64_t(k);
      out.write(g + "/connectivity", lines, {n, 2});
    }
  }

  // Each written frame as an XDMF grid of line segments (particle centre to centre) carrying the
  // normal force: ParaView draws the force network from it.
  std::string xdmf(const std::string& h5name) const override {
    if (written_ == 0) return "";
    std::ostringstream o;
    o << "    <Grid Name=\"contact_network\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < written_; ++k) {
      const long step = frames_[k].step;
      const std::size_t n = frames_[k].fn.size();
      const std::string g = h5name + ":/analysis/network/step_" + std::to_string(step);
      o << "     <Grid Name=\"network_" << step << "\" GridType=\"Uniform\">\n      <Time Value=\"" << step * dt_ << "\"/>\n"
        << "      <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << n << "\" NodesPerElement=\"2\">\n"
        << "        <DataItem Dimensions=\"" << n << " 2\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << g << "/connectivity</DataItem>\n"
        << "      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n"
        << "        <DataItem Dimensions=\"" << 2 * n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << g << "/endpoints</DataItem>\n"
        << "      </Geometry>\n      <Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "        <DataItem Dimensions=\"" << n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << g << "/normal_force</DataItem>\n"
        << "      </Attribute>\n     </Grid>\n";
    }
    o << "    </Grid>\n";
    return o.str();
  }

 private:
  struct Frame {
    long step = 0;
    std::vector<std::int64_t> pairs;
    std::vector<double> fn, force, midpoint, ends;
  };
  // The arrays of a frame by name (F: Frame or const Frame).
  template <class F>
  static auto values(F& f) {
    using Ptr = decltype(&f.fn);
    return std::array<std::pair<const char*, Ptr>, 4>{{{"normal_force", &f.fn}, {"force", &f.force}, {"midpoint", &f.midpoint}, {"endpoints", &f.ends}}};
  }
  int every_;
  double dt_;
  std::vector<Frame> frames_;  // every snapshot taken (kept: checkpoints carry them)
  std::size_t written_ = 0;    // how many of them are in the output file
};

}  // namespace repose
