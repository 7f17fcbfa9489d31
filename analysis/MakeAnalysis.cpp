// The analysis stage for every enabled execution space: the observers of an AnalysisSpec, each
// sampling through the engine's SampleSource on that space.
#include <chrono>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "analysis/Analysis.hpp"
#include "analysis/DynamicsObserver.hpp"
#include "analysis/ForceCorrelationObserver.hpp"
#include "analysis/ForceDistributionObserver.hpp"
#include "analysis/NetworkObserver.hpp"
#include "analysis/ProfileObserver.hpp"

namespace repose {

std::string memory_line(const std::vector<std::pair<std::string, std::size_t>>& memory, int ranks) {
  std::ostringstream s;
  std::size_t total = 0;
  s << "correlator memory per flowing particle" << (ranks > 1 ? " of the scene, held by rank 0 of " + std::to_string(ranks) : "") << ":";
  for (const auto& [name, bytes] : memory)
    if (bytes > 0) { s << (total ? " + " : " ") << name << " " << bytes << " B"; total += bytes; }
  s << " = " << total << " B";
  return s.str();
}

namespace {

template <class Space>
class ObserverSet final : public AnalysisStage {
 public:
  ObserverSet(const AnalysisSpec& spec, Engine& engine) {
    if (!spec.enabled) return;
    const SampleView<Space> first = source(engine).sample_view();
    ranks_ = first.ranks.size;
    const double dt = engine.setup().dt;
    if (spec.correlate_every > 0) add(std::make_unique<DynamicsObserver<Space>>(spec, first, dt));
    if (spec.force_every > 0) add(std::make_unique<ForceCorrelationObserver<Space>>(spec, first, dt, engine.thermo().n_flowing));
    if (spec.pf_every > 0) add(std::make_unique<ForceDistributionObserver<Space>>(spec));
    if (spec.profile_every > 0) add(std::make_unique<ProfileObserver<Space>>(spec, first));
    if (spec.network_every > 0) add(std::make_unique<NetworkObserver<Space>>(spec.network_every, dt));
  }

  long next_sample(long step) const override {
    long next = std::numeric_limits<long>::max();
    for (const auto& o : observers_) next = std::min(next, (step / o->every() + 1) * o->every());
    return next;
  }
  void sample(Engine& engine) override {
    const auto start = std::chrono::steady_clock::now();
    const long step = engine.step();
    bool scene = false;
    for (const auto& o : observers_) scene = scene || (step % o->every() == 0 && o->needs_scene());
    // Under MPI: the scene gathered only when an observer due needs it (every observer then reads it).
    const SampleView<Space> view = scene ? source(engine).sample_view() : source(engine).local_view();
    Kokkos::fence();
    view_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t k = 0; k < observers_.size(); ++k) {
      if (view.step % observers_[k]->every() != 0) continue;
      const auto t0 = std::chrono::steady_clock::now();
      observers_[k]->sample(view);
      Kokkos::fence();
      seconds_[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  std::vector<std::pair<std::string, double>> timings() const override {
    std::vector<std::pair<std::string, double>> out;
    for (std::size_t k = 0; k < observers_.size(); ++k) out.emplace_back(observers_[k]->name(), seconds_[k]);
    if (!observers_.empty()) out.emplace_back("gather", view_seconds_);
    return out;
  }
  void write(Hdf5File& out) override {
    for (auto& o : observers_) o->write(out);
  }
  void collect() override {
    for (auto& o : observers_) o->collect();
  }
  void save(Hdf5File& out) const override {
    for (const auto& o : observers_) o->save(out, "/analysis_state/" + o->name());
  }
  void load(const Hdf5Reader& in) override {
    for (const auto& o : observers_) {
      const std::string g = "/analysis_state/" + o->name();
      if (!in.has(g)) throw std::runtime_error(in.path() + ": the checkpoint has no state for the observer '" + o->name() +
                                               "' (was it written with other [analysis] settings?)");
      o->load(in, g);
    }
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "analysis:";
    if (observers_.empty()) s << " off";
    for (const auto& o : observers_) s << "\n  " << o->describe();
    if (!observers_.empty()) s << "\n  " << memory_line(memory(), ranks_);
    return s.str();
  }
  std::string xdmf(const std::string& h5name) const override {
    std::string s;
    for (const auto& o : observers_) s += o->xdmf(h5name);
    return s;
  }
  std::vector<std::pair<std::string, std::size_t>> memory() const override {
    std::vector<std::pair<std::string, std::size_t>> out;
    for (const auto& o : observers_) out.emplace_back(o->name(), o->bytes_per_particle());
    return out;
  }

 private:
  static SampleSource<Space>& source(Engine& engine) {
    auto* s = dynamic_cast<SampleSource<Space>*>(&engine);
    if (!s) throw std::logic_error("analysis: the engine does not run on " + std::string(Space::name()));
    return *s;
  }
  void add(std::unique_ptr<Observer<Space>> o) {
    observers_.push_back(std::move(o));
    seconds_.push_back(0.0);
  }
  std::vector<std::unique_ptr<Observer<Space>>> observers_;
  std::vector<double> seconds_;
  double view_seconds_ = 0;  // getting the sample: about nothing on one process, a gather under MPI
  int ranks_ = 1;            // that share the samples
};

}  // namespace

template <class Space>
std::unique_ptr<AnalysisStage> make_analysis(const AnalysisSpec& spec, Engine& engine) {
  return std::make_unique<ObserverSet<Space>>(spec, engine);
}

#ifdef KOKKOS_ENABLE_SERIAL
template std::unique_ptr<AnalysisStage> make_analysis<Kokkos::Serial>(const AnalysisSpec&, Engine&);
#endif
#ifdef KOKKOS_ENABLE_OPENMP
template std::unique_ptr<AnalysisStage> make_analysis<Kokkos::OpenMP>(const AnalysisSpec&, Engine&);
#endif
#ifdef KOKKOS_ENABLE_CUDA
template std::unique_ptr<AnalysisStage> make_analysis<Kokkos::Cuda>(const AnalysisSpec&, Engine&);
#endif

}  // namespace repose
