#pragma once
// Rows of per-particle Views packed into one buffer of doubles and back, in Kokkos kernels on the
// Views' own memory: what the halo exchange and the migration send. Integer fields (global ids,
// flags, image counts) travel as doubles, exact below 2^53.
#include <Kokkos_Core.hpp>

namespace repose {

template <class Space>
using RowIndex = Kokkos::View<int*, typename Space::memory_space>;
template <class Space>
using RowBuffer = Kokkos::View<double**, Kokkos::LayoutRight, typename Space::memory_space>;

// Values per row of a per-particle View (1, 3, or a row of partners...).
template <class V>
int row_width(const V& v) {
  return V::rank == 1 ? 1 : int(v.extent(1)) * (V::rank > 2 ? int(v.extent(2)) : 1);
}

// buf(k, off + e) = element e of row idx(k) of v (pack), or the reverse into row base + k (unpack).
template <class V, class B, class I, unsigned Rank = V::rank>
struct RowCopy;
template <class V, class B, class I>
struct RowCopy<V, B, I, 1> {
  V v; B buf; I idx; int base, off; bool pack;
  KOKKOS_INLINE_FUNCTION void operator()(int k) const {
    if (pack) buf(k, off) = double(v(idx(k)));
    else v(base + k) = typename V::non_const_value_type(buf(k, off));
  }
};
template <class V, class B, class I>
struct RowCopy<V, B, I, 2> {
  V v; B buf; I idx; int base, off; bool pack;
  KOKKOS_INLINE_FUNCTION void operator()(int k) const {
    for (std::size_t a = 0; a < v.extent(1); ++a) {
      if (pack) buf(k, off + a) = double(v(idx(k), a));
      else v(base + k, a) = typename V::non_const_value_type(buf(k, off + a));
    }
  }
};
template <class V, class B, class I>
struct RowCopy<V, B, I, 3> {
  V v; B buf; I idx; int base, off; bool pack;
  KOKKOS_INLINE_FUNCTION void operator()(int k) const {
    const std::size_t n2 = v.extent(2);
    for (std::size_t a = 0; a < v.extent(1); ++a)
      for (std::size_t b = 0; b < n2; ++b) {
        if (pack) buf(k, off + a * n2 + b) = double(v(idx(k), a, b));
        else v(base + k, a, b) = typename V::non_const_value_type(buf(k, off + a * n2 + b));
      }
  }
};

// A visitor that packs the rows idx(0..rows) of every View it is shown, one after the other.
template <class Space>
struct RowPacker {
  RowBuffer<Space> buf;
  RowIndex<Space> idx;
  int rows = 0, offset = 0;
  template <class V>
  void operator()(const V& v) {
    Kokkos::parallel_for("repose::pack_rows", Kokkos::RangePolicy<Space>(0, rows),
                         RowCopy<V, RowBuffer<Space>, RowIndex<Space>>{v, buf, idx, 0, offset, true});
    offset += row_width(v);
  }
};

// The reverse: rows base..base+rows of every View it is shown (which must have room) from buf.
template <class Space>
struct RowUnpacker {
  RowBuffer<Space> buf;
  int base = 0, rows = 0, offset = 0;
  template <class V>
  void operator()(const V& v) {
    Kokkos::parallel_for("repose::unpack_rows", Kokkos::RangePolicy<Space>(0, rows),
                         RowCopy<V, RowBuffer<Space>, RowIndex<Space>>{v, buf, {}, base, offset, false});
    offset += row_width(v);
  }
};

// Sums the row widths of the Views it is shown: the buffer's width.
struct RowWidth {
  int width = 0;
  template <class V>
  void operator()(const V& v) { width += row_width(v); }
};

// The indices i in [0, n) where keep(i) holds, in increasing order.
template <class Space, class Pred>
RowIndex<Space> select_rows(int n, const Pred& keep, int& count) {
  RowIndex<Space> idx(Kokkos::view_alloc("select", Kokkos::WithoutInitializing), n);
  count = 0;
  Kokkos::parallel_scan("repose::select_rows", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, int& sum, bool final) {
        if (keep(i)) {
          if (final) idx(sum) = i;
          ++sum;
        }
      },
      count);
  return idx;
}

}  // namespace repose
