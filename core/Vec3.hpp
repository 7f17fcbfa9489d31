#pragma once
// A small device-callable 3-vector for the contact kernels. Storage stays in Kokkos Views
// (structure of arrays); Vec3 only lives in registers inside a kernel.
#include <Kokkos_Core.hpp>
#include <cmath>

namespace repose {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  Vec3() = default;  // (no __host__ __device__ on a defaulted constructor: nvcc ignores it)
  KOKKOS_INLINE_FUNCTION Vec3(double a, double b, double c) : x(a), y(b), z(c) {}
  KOKKOS_INLINE_FUNCTION Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  KOKKOS_INLINE_FUNCTION Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
};

KOKKOS_INLINE_FUNCTION Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
KOKKOS_INLINE_FUNCTION Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
KOKKOS_INLINE_FUNCTION Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
KOKKOS_INLINE_FUNCTION Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_INLINE_FUNCTION double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
KOKKOS_INLINE_FUNCTION double norm2(const Vec3& a) { return dot(a, a); }
KOKKOS_INLINE_FUNCTION Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Kokkos 3.4 has no device-callable min/max for scalars; these serve both 3.4 and 4.x.
template <class T> KOKKOS_INLINE_FUNCTION T kmin(T a, T b) { return a < b ? a : b; }
template <class T> KOKKOS_INLINE_FUNCTION T kmax(T a, T b) { return a < b ? b : a; }

// Row i of an N x 3 View as a Vec3, and back.
template <class View>
KOKKOS_INLINE_FUNCTION Vec3 load3(const View& v, int i) { return {v(i, 0), v(i, 1), v(i, 2)}; }
template <class View>
KOKKOS_INLINE_FUNCTION void store3(const View& v, int i, const Vec3& a) { v(i, 0) = a.x; v(i, 1) = a.y; v(i, 2) = a.z; }

}  // namespace repose
