#pragma once
// Every rank's particles (or whole engine state) concatenated in rank order on every rank: what a
// checkpoint, a final configuration or a test needs. O(N) memory per rank: fine to 10^7
// particles; beyond that checkpoints should be written with parallel HDF5 instead.
#include <mpi.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "core/EngineState.hpp"
#include "core/Particles.hpp"
#include "core/ViewIO.hpp"

namespace repose {

// Every rank's values concatenated in rank order, on every rank, into `all` (whose capacity is
// kept, so a caller gathering every sample allocates nothing once it has grown). Counted in
// elements of T, so the 2^31 limit of MPI's int counts is on elements, not bytes.
template <class T>
void allgather_into(const std::vector<T>& local, std::vector<T>& all, MPI_Comm comm) {
  int size = 0;
  MPI_Comm_size(comm, &size);
  const long long mine = static_cast<long long>(local.size());
  std::vector<long long> sizes(size);
  MPI_Allgather(&mine, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, comm);
  std::vector<int> counts(size), offsets(size);
  long long total = 0;
  for (int r = 0; r < size; ++r) {
    counts[r] = int(sizes[r]);
    offsets[r] = int(total);
    total += sizes[r];
  }
  if (total > 2147483647LL) throw std::runtime_error("allgather: " + std::to_string(total) + " values exceed MPI's int counts");
  all.resize(std::size_t(total));
  MPI_Datatype element;
  MPI_Type_contiguous(int(sizeof(T)), MPI_BYTE, &element);
  MPI_Type_commit(&element);
  MPI_Allgatherv(local.data(), int(mine), element, all.data(), counts.data(), offsets.data(), element, comm);
  MPI_Type_free(&element);
}

template <class T>
std::vector<T> allgather(const std::vector<T>& local, MPI_Comm comm) {
  std::vector<T> all;
  allgather_into(local, all, comm);
  return all;
}

// What a repeated gather of particles reuses from one call to the next.
struct ParticleGatherBuffers {
  std::vector<double> send;
  std::vector<std::vector<double>> fields;  // one per particle field, every rank's rows
};

// Every rank's first `local.n` rows into `all` (reallocated only when the total changes).
template <class Space>
void gather_particles_into(const Particles<Space>& local, MPI_Comm comm, HostParticles& all, ParticleGatherBuffers& b) {
  int n = local.n;
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT, MPI_SUM, comm);
  if (all.n != n || all.capacity() != n) all.resize(n);
  Particles<Space>& mine = const_cast<Particles<Space>&>(local);  // for_each_field visits by reference only
  std::size_t k = 0;
  mine.for_each_field([&](auto& view) {
    if (b.fields.size() <= k) b.fields.emplace_back();
    to_vector_into(first_rows(view, local.n), b.send);
    allgather_into(b.send, b.fields[k++], comm);
  });
  k = 0;
  all.for_each_field([&](auto& view) { from_vector(view, b.fields[k++], "gathered particles"); });
}

inline HostParticles gather_particles(const HostParticles& local, MPI_Comm comm) {
  HostParticles all;
  ParticleGatherBuffers buffers;
  gather_particles_into(local, comm, all, buffers);
  return all;
}

EngineState gather_state(const EngineState& local, MPI_Comm comm);

}  // namespace repose
