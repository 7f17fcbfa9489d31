#pragma once
// Every Kokkos test runs on every enabled backend (Cabana-style test categories): a typed test
// over this list. REPOSE_FORCE_SERIAL (the `serial` preset) restricts it to Serial.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>

namespace repose::test {

using Backends = ::testing::Types<
#if defined(REPOSE_FORCE_SERIAL)
    Kokkos::Serial
#elif defined(KOKKOS_ENABLE_CUDA)
    Kokkos::Cuda
#elif defined(KOKKOS_ENABLE_SERIAL) && defined(KOKKOS_ENABLE_OPENMP)
    Kokkos::Serial, Kokkos::OpenMP
#elif defined(KOKKOS_ENABLE_OPENMP)
    Kokkos::OpenMP
#else
    Kokkos::Serial
#endif
    >;

struct BackendName {
  template <class T>
  static std::string GetName(int) { return T::name(); }
};

}  // namespace repose::test
