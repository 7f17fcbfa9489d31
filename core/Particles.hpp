#pragma once
// Particle state as a structure of Kokkos Views living in the execution space's memory.
// Every per-particle field is here, so reordering or migrating particles moves all of them.
// LayoutRight on every backend: the three components of a particle sit together (one cache line
// for a neighbour gather on CPUs), and host and device copies share a layout, so deep_copy works.
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <string>
#include <utility>

namespace repose {

enum ParticleFlag : std::uint8_t { Flowing = 0, Frozen = 1 };

template <class Space>
struct Particles {
  using memory_space = typename Space::memory_space;
  template <class T> using View = Kokkos::View<T, Kokkos::LayoutRight, memory_space>;

  int n = 0;        // particles owned by this process: rows [0, n)
  int n_ghost = 0;  // copies of other processes' particles (domain decomposition): rows [n, n + n_ghost)
  View<double* [3]> x, v, omega, f, torque;
  View<double* [3]> x_build;     // position at the last neighbour build (skin criterion)
  View<int* [2]> image;          // periodic image counts in x and y (unwrapped x = x + image * L)
  View<double*> radius, mass;
  View<std::int64_t*> gid;       // global id: the key of contact history, never a local index
  View<std::uint8_t*> flag;

  Particles() = default;
  explicit Particles(int count) { resize(count); }

  void resize(int count) {
    n = count;
    auto make3 = [&](View<double* [3]>& a, const char* name) { a = View<double* [3]>(std::string(name), n); };
    make3(x, "x"); make3(v, "v"); make3(omega, "omega"); make3(f, "f"); make3(torque, "torque");
    make3(x_build, "x_build");
    image = View<int* [2]>("image", n);
    radius = View<double*>("radius", n);
    mass = View<double*>("mass", n);
    gid = View<std::int64_t*>("gid", n);
    flag = View<std::uint8_t*>("flag", n);
  }

  // Calls visit(view) for every per-particle View, by reference (so it may replace it): reordering and
  // migration move exactly these.
  template <class Visit>
  void for_each_field(Visit&& visit) {
    visit(x); visit(v); visit(omega); visit(f); visit(torque); visit(x_build); visit(image);
    visit(radius); visit(mass); visit(gid); visit(flag);
  }

  int capacity() const { return int(x.extent(0)); }

  // Room for `rows` rows (owned and ghosts), with some slack; existing rows are kept.
  void grow(int rows) {
    if (rows <= capacity()) return;
    const int room = rows + rows / 8 + 16;
    for_each_field([&](auto& view) { Kokkos::resize(view, room); });
  }
};

// The first `rows` rows of a per-particle View.
template <class V>
auto first_rows(const V& v, int rows) {
  if constexpr (V::rank == 1) return Kokkos::subview(v, std::make_pair(0, rows));
  else if constexpr (V::rank == 2) return Kokkos::subview(v, std::make_pair(0, rows), Kokkos::ALL);
  else return Kokkos::subview(v, std::make_pair(0, rows), Kokkos::ALL, Kokkos::ALL);
}

// Host-side state, for scene builders, I/O and tests.
using HostParticles = Particles<Kokkos::DefaultHostExecutionSpace>;

// Copies the owned rows of src (ghosts are not copied).
template <class Dst, class Src>
void deep_copy_particles(Particles<Dst>& dst, const Particles<Src>& src) {
  if (dst.n != src.n || dst.capacity() != src.n) dst.resize(src.n);
  const int n = src.n;
  auto copy = [n](const auto& to, const auto& from) { Kokkos::deep_copy(first_rows(to, n), first_rows(from, n)); };
  copy(dst.x, src.x); copy(dst.v, src.v); copy(dst.omega, src.omega); copy(dst.f, src.f);
  copy(dst.torque, src.torque); copy(dst.x_build, src.x_build); copy(dst.image, src.image);
  copy(dst.radius, src.radius); copy(dst.mass, src.mass); copy(dst.gid, src.gid); copy(dst.flag, src.flag);
}

}  // namespace repose
