#pragma once
// The recorded contacts of one sample, gathered to host memory as a list sorted by pair key
// (lower gid, higher gid): what the host-side observers (F(t), network snapshots) work on.
// Orientation is canonical: forces act on the lower-gid partner, the normal points from the
// higher-gid partner to it, whichever row owned the contact.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/SampleView.hpp"

namespace repose {

struct ContactSnapshot {
  struct Contact {
    std::uint64_t key;          // lower gid << 32 | higher gid
    double force[3];            // total force on the lower-gid partner
    double normal_force[3];     // its normal part, f_n times the unit normal
    double fn;                  // signed normal force magnitude
    double midpoint[3];         // midpoint of the branch vector (for pictures)
    double ends[2][3];          // centre of the lower-gid partner, and of the other as seen from it
  };
  std::vector<Contact> contacts;

  static std::uint64_t key(std::int64_t a, std::int64_t b) {
    return std::uint64_t(std::min(a, b)) << 32 | std::uint64_t(std::max(a, b));
  }

  template <class Space>
  static ContactSnapshot gather(const SampleView<Space>& s) {
    return gather(s, [](std::int64_t) { return true; });
  }
  // Only the contacts whose lower gid passes keep(gid) (a rank's share under MPI).
  template <class Space, class Keep>
  static ContactSnapshot gather(const SampleView<Space>& s, Keep keep) {
    using Kokkos::HostSpace;
    const auto count = Kokkos::create_mirror_view_and_copy(HostSpace(), s.list.count);
    const auto neigh = Kokkos::create_mirror_view_and_copy(HostSpace(), s.list.neigh);
    const auto pf = Kokkos::create_mirror_view_and_copy(HostSpace(), s.stats.pair_force);
    const auto gid = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.gid);
    const auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.x);
    std::vector<Contact> found;
    for (int i = 0; i < s.p.n; ++i)
      for (int k = 0; k < count(i); ++k) {
        if (pf(i, k, 4) == 0.0) continue;
        const int j = neigh(i, k);
        if (!keep(std::min(gid(i), gid(j)))) continue;
        const double sign = gid(i) < gid(j) ? 1.0 : -1.0;  // i's force, turned onto the lower gid
        Vec3 del{x(i, 0) - x(j, 0), x(i, 1) - x(j, 1), x(i, 2) - x(j, 2)};
        s.box.minimum_image(del);
        const double r = std::sqrt(norm2(del));
        Contact c;
        c.key = key(gid(i), gid(j));
        c.fn = pf(i, k, 3);
        const double d[3] = {del.x, del.y, del.z};
        for (int a = 0; a < 3; ++a) {
          c.force[a] = sign * pf(i, k, a);
          c.normal_force[a] = sign * c.fn * d[a] / r;  // del / r points from j to i
          c.midpoint[a] = x(i, a) - 0.5 * d[a];
          c.ends[sign > 0 ? 0 : 1][a] = x(i, a);
          c.ends[sign > 0 ? 1 : 0][a] = x(i, a) - d[a];
        }
        found.push_back(c);
      }
    // Sort (key, index) pairs rather than the contacts themselves: a tenth of the bytes to move.
    std::vector<std::pair<std::uint64_t, int>> order(found.size());
    for (std::size_t k = 0; k < found.size(); ++k) order[k] = {found[k].key, int(k)};
    std::sort(order.begin(), order.end());
    ContactSnapshot snap;
    snap.contacts.reserve(found.size());
    for (const auto& o : order) snap.contacts.push_back(found[o.second]);
    return snap;
  }
};

}  // namespace repose
