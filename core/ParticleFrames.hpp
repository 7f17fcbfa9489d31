#pragma once
// Particle snapshots in the H5MD layout (de Buyl, Colberg, Hoefling 2014: /h5md, and
// /particles/all/{position,velocity,image}/{value,step,time}, box, species, id, radius), so that
// H5MD readers find positions and velocities, plus an XDMF description of every frame so that
// ParaView opens them (core/Xdmf.hpp). Particles are written in global-id order at every frame.
#include <string>
#include <unordered_map>
#include <vector>

#include "core/Box.hpp"
#include "core/Hdf5File.hpp"
#include "core/Particles.hpp"

namespace repose {

// Where each particle goes in the per-particle datasets: its rank in global-id order. Built from
// all particles; then each MPI rank writes its own particles at their rows (Hdf5File::*_rows).
class ParticleRows {
 public:
  explicit ParticleRows(const HostParticles& all);
  // `mine`'s particles in row order (indices into mine), and their rows.
  void place(const HostParticles& mine, std::vector<int>& order, std::vector<hsize_t>& rows) const;
  hsize_t total() const { return row_of_.size(); }

 private:
  std::unordered_map<std::int64_t, hsize_t> row_of_;
};

class ParticleFrames {
 public:
  // Writes the time-independent parts (/h5md, box, id, species, radius) of all particles.
  ParticleFrames(Hdf5File& out, const Box& box, const HostParticles& all);
  // One frame: this rank's particles (all of them on one process).
  void append(Hdf5File& out, const HostParticles& mine, long step, double time);
  const std::vector<long>& steps() const { return steps_; }
  const std::vector<double>& times() const { return times_; }
  int particles() const { return n_; }
  const ParticleRows& rows() const { return rows_; }

 private:
  int n_;
  ParticleRows rows_;
  std::vector<long> steps_;
  std::vector<double> times_;
};

// The XDMF description of the frames in `h5name` (referenced by its base name, so the two files
// move together), with `extra` grids appended (the contact network's). Frames are hyperslabs of
// the H5MD arrays, which ParaView's "XDMF Reader" reads (its Xdmf3 readers do not, in 5.11).
std::string particle_xdmf(const std::string& h5name, const ParticleFrames& frames, const std::string& extra = "");

}  // namespace repose
