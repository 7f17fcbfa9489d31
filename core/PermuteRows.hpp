#pragma once
// Moves the rows of a per-particle View to a new particle order (core/SpatialSort.hpp).
#include <Kokkos_Core.hpp>

namespace repose {

// v(i, ...) <- v(perm(i), ...) for a View of rank 1 to 3.
template <class Space, class V>
void permute_rows(const V& v, const Kokkos::View<int*, typename Space::memory_space>& perm) {
  if (v.extent(0) != perm.extent(0)) return;  // not allocated (e.g. no history in a frictionless run)
  V out(Kokkos::view_alloc(v.label(), Kokkos::WithoutInitializing), v.layout());
  const V in = v;
  Kokkos::parallel_for("repose::permute_rows", Kokkos::RangePolicy<Space>(0, int(perm.extent(0))), KOKKOS_LAMBDA(int i) {
    const int src = perm(i);
    if constexpr (V::rank == 1) {
      out(i) = in(src);
    } else if constexpr (V::rank == 2) {
      for (std::size_t a = 0; a < in.extent(1); ++a) out(i, a) = in(src, a);
    } else {
      for (std::size_t a = 0; a < in.extent(1); ++a)
        for (std::size_t b = 0; b < in.extent(2); ++b) out(i, a, b) = in(src, a, b);
    }
  });
  Kokkos::deep_copy(v, out);  // in place: every holder of v (integrator, kernels) sees the new order
}

}  // namespace repose
