#pragma once
// Every rank's particles (or whole engine state) concatenated in rank order on every rank: what a
// checkpoint, a final configuration or a test needs. O(N) memory per rank: fine to 10^7
// particles; beyond that checkpoints should be written with parallel HDF5 instead.
#include <mpi.h>

#include <vector>

#include "core/EngineState.hpp"
#include "core/Particles.hpp"

namespace repose {

// Every rank's values concatenated in rank order, on every rank.
template <class T>
std::vector<T> allgather(const std::vector<T>& local, MPI_Comm comm) {
  int size = 0;
  MPI_Comm_size(comm, &size);
  const long long mine = static_cast<long long>(local.size() * sizeof(T));
  std::vector<long long> bytes(size);
  MPI_Allgather(&mine, 1, MPI_LONG_LONG, bytes.data(), 1, MPI_LONG_LONG, comm);
  std::vector<int> counts(size), offsets(size);
  long long total = 0;
  for (int r = 0; r < size; ++r) {
    counts[r] = int(bytes[r]);
    offsets[r] = int(total);
    total += bytes[r];
  }
  std::vector<T> all(std::size_t(total) / sizeof(T));
  MPI_Allgatherv(local.data(), int(mine), MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, comm);
  return all;
}

HostParticles gather_particles(const HostParticles& local, MPI_Comm comm);
EngineState gather_state(const EngineState& local, MPI_Comm comm);

}  // namespace repose
