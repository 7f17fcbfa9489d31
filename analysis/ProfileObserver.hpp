#pragma once
// Depth profiles in bins of z, averaged over samples (flowing particles; contacts with the base
// count in the contact stress):
//   packing fraction    phi = sum of sphere volumes inside the bin (exact slab volumes) / bin volume
//   velocity            u = sum m v / sum m;  granular temperature T = (sum m |v|^2 / sum m - |u|^2) / 3
//   stress (compression positive), sigma = sigma_kinetic + sigma_contact with
//     sigma_kinetic_ab = (sum m v_a v_b - M u_a u_b) / V_bin, the particle counted in its centre's bin,
//     sigma_contact_ab = sum over contacts of f_a l_b (f on i from j, l = x_i - x_j) times the
//                        fraction of the branch vector's z extent inside the bin, / V_bin;
//   inertial number I = (du_x/dz) d / sqrt(sigma_zz / rho_p) (central differences, d = mean
//   flowing diameter, rho_p = flowing mass / flowing volume) and mu = |sigma_xz| / sigma_zz.
// Under MPI each rank adds its own particles and the contacts its rows hold, summed over the ranks
// at every sample.
#include <Kokkos_Core.hpp>
#include <cmath>
#include <sstream>
#include <vector>

#include "analysis/AnalysisSpec.hpp"
#include "analysis/ContactReductions.hpp"
#include "analysis/DepthBins.hpp"
#include "analysis/Observer.hpp"
#include "core/ThermoReduce.hpp"
#include "core/ViewIO.hpp"

namespace repose {

// Sample averages per bin; tensors row-major (bin, a, b).
struct DepthProfiles {
  long samples = 0;
  std::vector<double> z, phi, u, temperature, stress, stress_kinetic, inertial, mu;
};

namespace profile {
enum Field : int { Volume, Mass, Px, Py, Pz, Mv2, Kxx, Kyy, Kzz, Kxz, Kxy, Kyz, C0, Count = C0 + 9 };
}  // namespace profile

template <class Space>
class ProfileObserver final : public Observer<Space> {
 public:
  ProfileObserver(const AnalysisSpec& spec, const SampleView<Space>& first)
      : every_(spec.profile_every), bins_(DepthBins::covering(first.p, spec.bin_width)),
        sums_("profile_sums", bins_.count, profile::Count), area_(first.box.length(0) * first.box.length(1)) {
    diameter_and_density(first);
  }

  int every() const override { return every_; }
  std::string name() const override { return "profiles"; }
  bool needs_scene() const override { return false; }
  std::string describe() const override {
    std::ostringstream o;
    o << "depth profiles in " << bins_.count << " bins of " << bins_.width << " from z = " << bins_.z0 << " every " << every_
      << " steps: phi, u, T, stress (kinetic + contact), I, mu";
    return o.str();
  }

  void sample(const SampleView<Space>& s) override {
    Kokkos::Profiling::pushRegion("repose::ProfileObserver");
    if (fresh_.extent(0) != sums_.extent(0)) fresh_ = decltype(fresh_)("profile_sample_sums", bins_.count, profile::Count);
    particles(s);
    contacts(s);
    add_sample(sums_, fresh_, s);
    ++samples_;
    Kokkos::Profiling::popRegion();
  }

  void write(Hdf5File& out) override;
  void save(Hdf5File& out, const std::string& g) const override {
    out.write(g + "/bins", bins_.as_vector(), {3});
    out.write(g + "/sums", to_vector(sums_), shape_of(sums_));
    out.write(g + "/samples", std::vector<std::int64_t>{samples_}, {1});
  }
  void load(const Hdf5Reader& in, const std::string& g) override {
    bins_ = DepthBins::from_vector(in.doubles(g + "/bins"));
    sums_ = decltype(sums_)("profile_sums", bins_.count, profile::Count);
    from_vector(sums_, in.doubles(g + "/sums"), in.path() + ": " + g + "/sums");
    samples_ = in.integers(g + "/samples").at(0);
  }
  DepthProfiles result() const;
  const DepthBins& bins() const { return bins_; }

  // Kernels. Public: nvcc does not allow extended lambdas in private member functions.
  void particles(const SampleView<Space>& s) {
    using namespace profile;
    const auto sums = fresh_;
    const auto x = s.p.x, v = s.p.v;
    const auto m = s.p.mass, r = s.p.radius;
    const auto flag = s.p.flag;
    const DepthBins bins = bins_;
    const int n = s.p.n;
    // One thread per bin, the particles in index order: the same sums bit for bit however the
    // threads are scheduled (atomic adds would sum in the order the threads reach a bin).
    Kokkos::parallel_for("repose::profile_particles", Kokkos::RangePolicy<Space>(0, bins.count), KOKKOS_LAMBDA(int b) {
      for (int i = 0; i < n; ++i) {
        if (flag(i) == Frozen) continue;
        const double z = x(i, 2), ri = r(i), mi = m(i);
        if (b >= bins.of(z - ri) && b <= bins.of(z + ri)) sums(b, Volume) += bins.sphere_volume_in(b, z, ri);
        if (bins.of(z) != b) continue;
        const double vx = v(i, 0), vy = v(i, 1), vz = v(i, 2);
        const double add[] = {mi, mi * vx, mi * vy, mi * vz, mi * (vx * vx + vy * vy + vz * vz),
                              mi * vx * vx, mi * vy * vy, mi * vz * vz, mi * vx * vz, mi * vx * vy, mi * vy * vz};
        for (int f = 0; f < 11; ++f) sums(b, Mass + f) += add[f];
      }
    });
  }

  void contacts(const SampleView<Space>& s) {
    using namespace profile;
    const auto sums = fresh_;
    const auto x = s.p.x;
    const auto count = s.list.count;
    const auto neigh = s.list.neigh;
    const auto pf = s.stats.pair_force;
    const DepthBins bins = bins_;
    const Box box = s.box;
    const int n = s.p.n;
    // One thread per bin, in the contacts' order (see particles()).
    Kokkos::parallel_for("repose::profile_contacts", Kokkos::RangePolicy<Space>(0, bins.count), KOKKOS_LAMBDA(int b) {
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < count(i); ++k) {
          if (pf(i, k, 4) == 0.0) continue;
          const int j = neigh(i, k);
          const double zi = x(i, 2), zj = x(j, 2);
          if (b < bins.of(kmin(zi, zj)) || b > bins.of(kmax(zi, zj))) continue;
          const double w = bins.segment_fraction_in(b, zj, zi);
          if (!(w > 0)) continue;
          Vec3 l{x(i, 0) - x(j, 0), x(i, 1) - x(j, 1), zi - zj};
          box.minimum_image(l);
          const double f[3] = {pf(i, k, 0), pf(i, k, 1), pf(i, k, 2)}, lv[3] = {l.x, l.y, l.z};
          for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) sums(b, C0 + 3 * a + c) += w * f[a] * lv[c];
        }
    });
  }

  void diameter_and_density(const SampleView<Space>& s) {
    const auto m = s.p.mass, r = s.p.radius;
    const double mass = sum_flowing(s.p, KOKKOS_LAMBDA(int i) { return m(i); });
    const double vol = sum_flowing(s.p, KOKKOS_LAMBDA(int i) { return 4.18879020478639098 * r(i) * r(i) * r(i); });
    const double diam = sum_flowing(s.p, KOKKOS_LAMBDA(int i) { return 2.0 * r(i); });
    const double n = sum_flowing(s.p, KOKKOS_LAMBDA(int) { return 1.0; });
    density_ = vol > 0 ? mass / vol : 0.0;
    diameter_ = n > 0 ? diam / n : 0.0;
  }

 private:
  int every_;
  DepthBins bins_;
  Kokkos::View<double**, typename Space::memory_space> sums_;  // (bin, profile::Field)
  Kokkos::View<double**, typename Space::memory_space> fresh_;  // the same, of the sample being taken
  double area_, density_ = 0, diameter_ = 0;
  long samples_ = 0;
};

template <class Space>
DepthProfiles ProfileObserver<Space>::result() const {
  using namespace profile;
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sums_);
  const int nb = bins_.count;
  const double vbin = area_ * bins_.width, ns = double(std::max(samples_, 1L));
  DepthProfiles r;
  r.samples = samples_;
  r.z.resize(nb); r.phi.resize(nb); r.u.resize(3 * nb); r.temperature.resize(nb);
  r.stress.resize(9 * nb); r.stress_kinetic.resize(9 * nb); r.inertial.resize(nb); r.mu.resize(nb);
  const int second[3][3] = {{Kxx, Kxy, Kxz}, {Kxy, Kyy, Kyz}, {Kxz, Kyz, Kzz}};
  for (int b = 0; b < nb; ++b) {
    r.z[b] = bins_.centre(b);
    r.phi[b] = h(b, Volume) / (vbin * ns);
    const double mass = h(b, Mass);
    double u[3] = {0, 0, 0};
    if (mass > 0) for (int a = 0; a < 3; ++a) u[a] = h(b, Px + a) / mass;
    for (int a = 0; a < 3; ++a) r.u[3 * b + a] = u[a];
    r.temperature[b] = mass > 0 ? (h(b, Mv2) / mass - (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])) / 3.0 : 0.0;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) {
        const double kin = (h(b, second[a][c]) - mass * u[a] * u[c]) / (vbin * ns);
        r.stress_kinetic[9 * b + 3 * a + c] = kin;
        r.stress[9 * b + 3 * a + c] = kin + h(b, C0 + 3 * a + c) / (vbin * ns);
      }
  }
  for (int b = 0; b < nb; ++b) {
    const int lo = b > 0 ? b - 1 : b, hi = b + 1 < nb ? b + 1 : b;
    const double shear_rate = (r.u[3 * hi] - r.u[3 * lo]) / ((hi - lo) * bins_.width);
    const double szz = r.stress[9 * b + 8];
    r.inertial[b] = szz > 0 ? std::fabs(shear_rate) * diameter_ / std::sqrt(szz / density_) : 0.0;
    r.mu[b] = szz > 0 ? std::fabs(r.stress[9 * b + 2]) / szz : 0.0;
  }
  return r;
}

template <class Space>
void ProfileObserver<Space>::write(Hdf5File& out) {
  const DepthProfiles r = result();
  const hsize_t n = r.z.size();
  out.put("/analysis/profiles/z", r.z, {n});
  out.put("/analysis/profiles/packing_fraction", r.phi, {n});
  out.put("/analysis/profiles/velocity", r.u, {n, 3});
  out.put("/analysis/profiles/granular_temperature", r.temperature, {n});
  out.put("/analysis/profiles/stress", r.stress, {n, 3, 3});
  out.put("/analysis/profiles/stress_kinetic", r.stress_kinetic, {n, 3, 3});
  out.put("/analysis/profiles/inertial_number", r.inertial, {n});
  out.put("/analysis/profiles/mu", r.mu, {n});
  out.put("/analysis/profiles/samples", {double(r.samples)}, {1});
}

}  // namespace repose
