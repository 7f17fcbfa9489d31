#pragma once
// Moves the rows of a per-particle View to a new particle order (core/SpatialSort.hpp).
#include <Kokkos_Core.hpp>

#include "core/Particles.hpp"

namespace repose {

// out(i, ...) = in(perm(i), ...), one functor per View rank (nvcc allows no constexpr-if captures).
template <class V, class P, unsigned Rank = V::rank>
struct GatherRows;

template <class V, class P>
struct GatherRows<V, P, 1> {
  V out, in; P perm;
  KOKKOS_INLINE_FUNCTION void operator()(int i) const { out(i) = in(perm(i)); }
};
template <class V, class P>
struct GatherRows<V, P, 2> {
  V out, in; P perm;
  KOKKOS_INLINE_FUNCTION void operator()(int i) const {
    for (std::size_t a = 0; a < in.extent(1); ++a) out(i, a) = in(perm(i), a);
  }
};
template <class V, class P>
struct GatherRows<V, P, 3> {
  V out, in; P perm;
  KOKKOS_INLINE_FUNCTION void operator()(int i) const {
    for (std::size_t a = 0; a < in.extent(1); ++a)
      for (std::size_t b = 0; b < in.extent(2); ++b) out(i, a, b) = in(perm(i), a, b);
  }
};

// v(i, ...) <- v(perm(i), ...) for the rows perm covers (the owned particles), in place: every
// holder of v (integrator, kernels) sees the new order. Rows beyond perm (ghosts) are left alone.
template <class Space, class V>
void permute_rows(const V& v, const Kokkos::View<int*, typename Space::memory_space>& perm) {
  using P = Kokkos::View<int*, typename Space::memory_space>;
  const int rows = int(perm.extent(0));
  if (int(v.extent(0)) < rows) return;  // not allocated (e.g. no history in a frictionless run)
  V out(Kokkos::view_alloc(v.label(), Kokkos::WithoutInitializing), v.layout());
  Kokkos::parallel_for("repose::permute_rows", Kokkos::RangePolicy<Space>(0, rows), GatherRows<V, P>{out, v, perm});
  Kokkos::deep_copy(first_rows(v, rows), first_rows(out, rows));
}

}  // namespace repose
