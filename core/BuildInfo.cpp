#include "core/BuildInfo.hpp"

#include "ReposeGitHash.h"  // generated at build time: REPOSE_GIT_HASH

#include <hdf5.h>
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <sstream>

namespace repose {

BuildInfo build_info() {
  BuildInfo b;
  b.version = REPOSE_VERSION;
  b.git_hash = REPOSE_GIT_HASH;
  std::ostringstream k;
  k << KOKKOS_VERSION / 10000 << "." << (KOKKOS_VERSION / 100) % 100 << "." << KOKKOS_VERSION % 100;
  b.kokkos_version = k.str();
#ifdef KOKKOS_ENABLE_SERIAL
  b.backends += "Serial ";
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  b.backends += "OpenMP ";
#endif
#ifdef KOKKOS_ENABLE_CUDA
  b.backends += "Cuda ";
#endif
#ifdef KOKKOS_ENABLE_HIP
  b.backends += "HIP ";
#endif
  if (!b.backends.empty()) b.backends.pop_back();
  char lib[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(lib, &len);  // allowed before MPI_Init (MPI-3)
  b.mpi_library = std::string(lib, len);
  while (!b.mpi_library.empty() && (b.mpi_library.back() == '\n' || b.mpi_library.back() == '\0')) b.mpi_library.pop_back();
  if (auto comma = b.mpi_library.find(','); comma != std::string::npos) b.mpi_library.resize(comma);
  unsigned maj, min, rel;
  H5get_libversion(&maj, &min, &rel);
  b.hdf5_version = std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel);
#ifdef H5_HAVE_PARALLEL
  b.hdf5_version += " (parallel)";
#endif
  b.compiler = __VERSION__;
  b.target_cpu = REPOSE_TARGET_CPU;
  return b;
}

std::string format(const BuildInfo& b) {
  std::ostringstream o;
  o << "Repose " << b.version << " (" << b.git_hash << ")\n"
    << "  Kokkos " << b.kokkos_version << ", backends: " << b.backends << ", default execution space: "
    << Kokkos::DefaultExecutionSpace::name() << "\n"
    << "  MPI: " << b.mpi_library << "\n"
    << "  HDF5 " << b.hdf5_version << "\n"
    << "  compiler: " << b.compiler << ", host code for the " << b.target_cpu << " CPU";
  return o.str();
}

}  // namespace repose
