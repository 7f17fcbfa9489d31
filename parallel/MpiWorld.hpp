#pragma once
// The program's place in an MPI job: MPI is started only when the program was launched by an MPI
// launcher (mpirun sets these variables), so a plain `repose run` needs no MPI runtime at all.
#include <mpi.h>

#include <cstdlib>

namespace repose {

inline bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

struct MpiWorld {
  int rank = 0, size = 1;
};

// Rank and size of MPI_COMM_WORLD; {0, 1} when MPI was not initialised.
inline MpiWorld mpi_world() {
  int on = 0;
  MPI_Initialized(&on);
  MpiWorld w;
  if (!on) return w;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

}  // namespace repose
