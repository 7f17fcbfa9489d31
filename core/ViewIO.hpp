#pragma once
// Kokkos Views to and from flat row-major vectors (for checkpoints): explicit index order, so a
// checkpoint written by one backend (LayoutRight on the host, LayoutLeft on a GPU) reads on any.
#include <Kokkos_Core.hpp>
#include <hdf5.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace repose {

// Into `out`, whose capacity is kept (for callers that convert the same View repeatedly).
template <class View>
void to_vector_into(const View& v, std::vector<double>& out) {
  const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  out.clear();
  out.reserve(h.size());
  const std::size_t e1 = View::rank > 1 ? h.extent(1) : 1, e2 = View::rank > 2 ? h.extent(2) : 1, e3 = View::rank > 3 ? h.extent(3) : 1;
  for (std::size_t i = 0; i < h.extent(0); ++i)
    for (std::size_t j = 0; j < e1; ++j)
      for (std::size_t k = 0; k < e2; ++k)
        for (std::size_t l = 0; l < e3; ++l) out.push_back(double(h.access(i, j, k, l)));
}

template <class View>
std::vector<double> to_vector(const View& v) {
  std::vector<double> out;
  to_vector_into(v, out);
  return out;
}

template <class View>
std::vector<hsize_t> shape_of(const View& v) {
  std::vector<hsize_t> s;
  for (unsigned r = 0; r < View::rank; ++r) s.push_back(v.extent(r));
  return s;
}

// Fills `v` (already of the right extents) from `data`; a size mismatch names `what`.
template <class View>
void from_vector(const View& v, const std::vector<double>& data, const std::string& what) {
  if (data.size() != v.size())
    throw std::runtime_error(what + ": " + std::to_string(data.size()) + " values where " + std::to_string(v.size()) + " belong");
  auto h = Kokkos::create_mirror_view(v);
  using T = typename View::non_const_value_type;
  const std::size_t e1 = View::rank > 1 ? h.extent(1) : 1, e2 = View::rank > 2 ? h.extent(2) : 1, e3 = View::rank > 3 ? h.extent(3) : 1;
  std::size_t n = 0;
  for (std::size_t i = 0; i < h.extent(0); ++i)
    for (std::size_t j = 0; j < e1; ++j)
      for (std::size_t k = 0; k < e2; ++k)
        for (std::size_t l = 0; l < e3; ++l) h.access(i, j, k, l) = T(data[n++]);
  Kokkos::deep_copy(v, h);
}

}  // namespace repose
