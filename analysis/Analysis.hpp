#pragma once
// The in-situ analysis stage: the observers a run asks for ([analysis] in the configuration),
// sampled by the driver at their intervals on the engine's own execution space, and written
// into the run's HDF5 file as they go (a crash loses at most the last interval).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "analysis/AnalysisSpec.hpp"
#include "core/Engine.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"

namespace repose {

class AnalysisStage {
 public:
  virtual ~AnalysisStage() = default;
  // The first step after `step` at which some observer samples (a huge number if none does).
  virtual long next_sample(long step) const = 0;
  // Samples the observers due at the engine's current step; the engine's last step must have
  // recorded its contacts (Engine::run(steps, true)).
  virtual void sample(Engine& engine) = 0;
  virtual void write(Hdf5File& out) = 0;
  virtual std::string describe() const = 0;
  // Per observer (name, bytes per flowing particle once full, this rank's share under MPI; see
  // Observer::bytes_per_particle).
  virtual std::vector<std::pair<std::string, std::size_t>> memory() const = 0;
  virtual std::string xdmf(const std::string& h5name) const = 0;  // the observers' XDMF grids
  // Collective under MPI: every rank calls it before rank 0 saves (Observer::collect).
  virtual void collect() = 0;
  // Every observer's state into a checkpoint (/analysis_state/NAME), and back.
  virtual void save(Hdf5File& out) const = 0;
  virtual void load(const Hdf5Reader& in) = 0;
  // Seconds spent sampling, per observer (name, seconds), then ("gather", seconds) spent getting
  // whole-scene samples (under MPI gathered on every rank), for the run log and benchmarks.
  virtual std::vector<std::pair<std::string, double>> timings() const = 0;
};

// "correlator memory per flowing particle: NAME B + ... = TOTAL B" (observers holding none left
// out); on `ranks` > 1 MPI ranks it names rank 0's share.
std::string memory_line(const std::vector<std::pair<std::string, std::size_t>>& memory, int ranks = 1);

// The stage for an engine made by make_engine<Space>: same execution space, same memory.
template <class Space>
std::unique_ptr<AnalysisStage> make_analysis(const AnalysisSpec& spec, Engine& engine);

}  // namespace repose
