#pragma once
// An observer samples the engine every `every()` steps through a SampleView on the engine's own
// execution space, and writes its results (so far) into the run's HDF5 file when asked.
#include <cstddef>
#include <string>

#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"
#include "core/SampleView.hpp"

namespace repose {

template <class Space>
class Observer {
 public:
  virtual ~Observer() = default;
  virtual int every() const = 0;
  virtual void sample(const SampleView<Space>& view) = 0;
  // true: sample() needs the whole scene with its contacts (under MPI gathered on every rank at
  // this sample, O(N) per rank); false: it takes SampleSource::local_view() and routes its share.
  virtual bool needs_scene() const { return true; }
  virtual void write(Hdf5File& out) = 0;
  virtual std::string name() const = 0;      // short, for timings
  virtual std::string describe() const = 0;  // one line for the run log
  // Memory per flowing particle once the observer's store is full (F(t)'s lists grow with the
  // contacts: projected from the mean list so far); under MPI this rank's share of it.
  virtual std::size_t bytes_per_particle() const { return 0; }
  // XDMF grids describing what the observer wrote into `h5name`, if ParaView can show it.
  virtual std::string xdmf(const std::string& /*h5name*/) const { return ""; }
  // Collective under MPI, on every rank before save() on rank 0: brings a state shared out over
  // the ranks (parallel/RankShare.hpp) onto rank 0.
  virtual void collect() {}
  // The observer's whole state under `group` of a checkpoint, and back (an exact continuation;
  // every rank loads, each its share).
  virtual void save(Hdf5File& out, const std::string& group) const = 0;
  virtual void load(const Hdf5Reader& in, const std::string& group) = 0;
};

}  // namespace repose
