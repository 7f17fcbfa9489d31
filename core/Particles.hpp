#pragma once
// Particle state as a structure of Kokkos Views living in the execution space's memory.
// Every per-particle field is here, so reordering or migrating particles moves all of them.
// LayoutRight on every backend: the three components of a particle sit together (one cache line
// for a neighbour gather on CPUs), and host and device copies share a layout, so deep_copy works.
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <string>

namespace repose {

enum ParticleFlag : std::uint8_t { Flowing = 0, Frozen = 1 };

template <class Space>
struct Particles {
  using memory_space = typename Space::memory_space;
  template <class T> using View = Kokkos::View<T, Kokkos::LayoutRight, memory_space>;

  int n = 0;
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
};

// Host-side state, for scene builders, I/O and tests.
using HostParticles = Particles<Kokkos::DefaultHostExecutionSpace>;

template <class Dst, class Src>
void deep_copy_particles(Particles<Dst>& dst, const Particles<Src>& src) {
  if (dst.n != src.n) dst.resize(src.n);
  Kokkos::deep_copy(dst.x, src.x); Kokkos::deep_copy(dst.v, src.v);
  Kokkos::deep_copy(dst.omega, src.omega); Kokkos::deep_copy(dst.f, src.f);
  Kokkos::deep_copy(dst.torque, src.torque); Kokkos::deep_copy(dst.x_build, src.x_build);
  Kokkos::deep_copy(dst.image, src.image); Kokkos::deep_copy(dst.radius, src.radius);
  Kokkos::deep_copy(dst.mass, src.mass); Kokkos::deep_copy(dst.gid, src.gid);
  Kokkos::deep_copy(dst.flag, src.flag);
}

}  // namespace repose
