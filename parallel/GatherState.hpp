#pragma once
// Every rank's particles (or whole engine state) concatenated in rank order on every rank: what a
// checkpoint, a final configuration or a test needs. O(N) memory per rank: fine to 10^7
// particles; beyond that checkpoints should be written with parallel HDF5 instead.
#include <mpi.h>

#include "core/EngineState.hpp"
#include "core/Particles.hpp"

namespace repose {

HostParticles gather_particles(const HostParticles& local, MPI_Comm comm);
EngineState gather_state(const EngineState& local, MPI_Comm comm);

}  // namespace repose
