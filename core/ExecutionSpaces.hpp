#pragma once
// Which Kokkos execution spaces Repose runs on. The engines are templates on the space; the
// `repose` program uses DefaultSpace, and the tests are instantiated for every enabled host space
// (and for CUDA when it is enabled: compiled, and run where a GPU exists).
#include <Kokkos_Core.hpp>

namespace repose {

#ifdef REPOSE_FORCE_SERIAL
using DefaultSpace = Kokkos::Serial;
#else
using DefaultSpace = Kokkos::DefaultExecutionSpace;
#endif

template <class Space>
using DeviceOf = Kokkos::Device<Space, typename Space::memory_space>;

}  // namespace repose
