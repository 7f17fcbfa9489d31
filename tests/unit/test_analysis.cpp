// The observers against brute-force recomputation from the dumped configuration: a small chute
// with an undamped frictionless Hooke law, so that every contact force follows from the positions
// alone (f_n = k_n overlap along the line of centres) and an O(N^2) search finds every contact.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "Backends.hpp"
#include "analysis/ContactReductions.hpp"
#include "analysis/DynamicsObserver.hpp"
#include "analysis/ForceCorrelationObserver.hpp"
#include "analysis/ForceDistributionObserver.hpp"
#include "analysis/ProfileObserver.hpp"
#include "core/ChuteScene.hpp"
#include "core/SoftSphereEngine.hpp"

namespace repose::test {

template <class Space>
class Analysis : public ::testing::Test {};
TYPED_TEST_SUITE(Analysis, Backends, BackendName);

struct BruteContact {
  std::uint64_t key;
  double fn, f[3], l[3];  // force on the lower gid, branch vector from the higher gid to it
  double z_lo, z_hi;      // z of the lower-gid and higher-gid partners
  bool base;
};

std::map<std::uint64_t, BruteContact> brute_contacts(const HostParticles& h, const Box& box, double kn) {
  std::map<std::uint64_t, BruteContact> out;
  for (int i = 0; i < h.n; ++i)
    for (int j = i + 1; j < h.n; ++j) {
      if (h.flag(i) == Frozen && h.flag(j) == Frozen) continue;
      Vec3 d{h.x(i, 0) - h.x(j, 0), h.x(i, 1) - h.x(j, 1), h.x(i, 2) - h.x(j, 2)};
      box.minimum_image(d);
      const double r = std::sqrt(norm2(d)), overlap = h.radius(i) + h.radius(j) - r;
      if (overlap <= 0) continue;
      const int a = h.gid(i) < h.gid(j) ? i : j;
      const double s = a == i ? 1.0 : -1.0;  // d points from j to i; turn it to point to a
      BruteContact c;
      c.key = ContactSnapshot::key(h.gid(i), h.gid(j));
      c.fn = kn * overlap;
      const double dv[3] = {d.x, d.y, d.z};
      for (int k = 0; k < 3; ++k) { c.l[k] = s * dv[k]; c.f[k] = c.fn * c.l[k] / r; }
      c.z_lo = h.x(a, 2);
      c.z_hi = h.x(a == i ? j : i, 2);
      c.base = h.flag(i) == Frozen || h.flag(j) == Frozen;
      out[c.key] = c;
    }
  return out;
}

// A small chute settled into a dense pile (with damping and friction; once per program, and kept
// until exit: its views must not outlive Kokkos, so it is never destroyed).
const Scene& settled_chute() {
  static const Scene* scene = new Scene([] {
    ChuteSpec spec;
    spec.lx = 8; spec.ly = 5; spec.n_flowing = 300; spec.seed = 11;
    Scene s = build_chute(spec);
    EngineSetup settle;
    settle.box = s.box;
    settle.walls = s.walls(settle.params);
    settle.gravity = {1.0, 0.0};
    auto engine = make_engine<Kokkos::DefaultHostExecutionSpace>(settle, s.particles);
    engine->run(70000);
    s.particles = engine->host_state();
    return s;
  }());
  return *scene;
}

// The settled pile let go at 24 deg with an undamped frictionless law, and its engine.
template <class Space>
struct ElasticChute {
  Scene scene = settled_chute();
  EngineSetup setup;
  std::unique_ptr<Engine> engine;
  ElasticChute() {
    setup.box = scene.box;
    setup.friction = false;
    setup.params.gamma_n = 0;
    setup.walls = scene.walls(setup.params);
    setup.gravity = {1.0, 24.0};
    engine = make_engine<Space>(setup, scene.particles);
    engine->run(1000);
  }
  SampleView<Space> advance(long steps) {
    engine->run(steps, true);
    return dynamic_cast<SampleSource<Space>&>(*engine).sample_view();
  }
  HostParticles host() const { return engine->host_state(); }
};

TYPED_TEST(Analysis, CoordinationAndForceDistributionMatchBruteForce) {
  ElasticChute<TypeParam> chute;
  AnalysisSpec spec;
  ForceDistributionObserver<TypeParam> pf(spec);
  std::vector<long> expected[3];
  for (auto& e : expected) e.assign(spec.pf_bins + 2, 0);
  for (int sample = 0; sample < 4; ++sample) {
    const SampleView<TypeParam> view = chute.advance(700);
    const HostParticles h = chute.host();
    const auto contacts = brute_contacts(h, chute.setup.box, chute.setup.params.kn);
    // The undamped pile dilates as it flows: 247 contacts at the first sample and 96 to 133 at the
    // last, depending on the rounding (default or -march=native build). 50 keeps every sample a
    // real comparison; the total over the samples is checked below.
    ASSERT_GT(contacts.size(), 50u);
    int n_flowing = 0;
    for (int i = 0; i < h.n; ++i) n_flowing += h.flag(i) != Frozen;
    double ff = 0, fb = 0, sum = 0;
    for (const auto& [key, c] : contacts) { (c.base ? fb : ff) += 1; sum += c.fn; }
    const ContactCensus census_now = census(view);
    EXPECT_EQ(census_now.flowing_pairs, ff);
    EXPECT_EQ(census_now.base_pairs, fb);
    EXPECT_DOUBLE_EQ(census_now.z_all(), (2 * ff + fb) / n_flowing);
    EXPECT_DOUBLE_EQ(census_now.z_flowing(), 2 * ff / n_flowing);
    // The /thermo time series counts the same contacts, and contacts with the floor wall as base ones.
    double floor_contacts = 0;
    for (int i = 0; i < h.n; ++i)
      if (h.flag(i) != Frozen && h.x(i, 2) - chute.scene.floor_z < h.radius(i)) ++floor_contacts;
    const Thermo th = chute.engine->thermo();
    EXPECT_DOUBLE_EQ(th.z_all, (2 * ff + fb + floor_contacts) / n_flowing);
    EXPECT_DOUBLE_EQ(th.z_flowing, 2 * ff / n_flowing);
    pf.sample(view);
    const double z = (2 * ff + fb) / n_flowing, mean = sum / contacts.size();
    const int cls = z > spec.z_high ? 1 : z < spec.z_low ? 2 : 0;
    for (const auto& [key, c] : contacts) {
      const double u = c.fn / mean * spec.pf_bins / spec.pf_max;
      const int b = u < 0 ? 0 : u >= spec.pf_bins ? spec.pf_bins + 1 : int(u) + 1;
      ++expected[0][b];
      if (cls) ++expected[cls][b];
    }
  }
  for (int c = 0; c < 3; ++c) {
    const std::vector<long> got = pf.counts(c);
    long mismatched = 0;  // a force within round-off of a bin edge may fall either side
    for (std::size_t b = 0; b < got.size(); ++b) mismatched += std::labs(got[b] - expected[c][b]);
    EXPECT_LE(mismatched, 2) << "class " << c;
  }
  long total = 0;
  for (long n : pf.counts(0)) total += n;
  EXPECT_GT(total, 400);
}

TYPED_TEST(Analysis, DepthProfilesMatchBruteForce) {
  ElasticChute<TypeParam> chute;
  AnalysisSpec spec;
  spec.bin_width = 0.7;  // not commensurate with the diameter: spheres and branches straddle bins
  const SampleView<TypeParam> view = chute.advance(500);
  ProfileObserver<TypeParam> obs(spec, view);
  obs.sample(view);
  const DepthProfiles r = obs.result();
  const DepthBins bins = obs.bins();
  const HostParticles h = chute.host();
  const int nb = bins.count;
  const double vbin = chute.setup.box.length(0) * chute.setup.box.length(1) * bins.width;
  std::vector<double> vol(nb), mass(nb), mom(3 * nb), mvv(9 * nb), contact(9 * nb);
  for (int i = 0; i < h.n; ++i) {
    if (h.flag(i) == Frozen) continue;
    const double zc = h.x(i, 2), ri = h.radius(i), mi = h.mass(i);
    const int slices = 4000;  // midpoint rule over the sphere's cross-sections
    for (int s = 0; s < slices; ++s) {
      const double z = zc - ri + (s + 0.5) * 2 * ri / slices;
      vol[bins.of(z)] += M_PI * (ri * ri - (z - zc) * (z - zc)) * 2 * ri / slices;
    }
    const int b = bins.of(zc);
    mass[b] += mi;
    for (int a = 0; a < 3; ++a) {
      mom[3 * b + a] += mi * h.v(i, a);
      for (int c = 0; c < 3; ++c) mvv[9 * b + 3 * a + c] += mi * h.v(i, a) * h.v(i, c);
    }
  }
  for (const auto& [key, c] : brute_contacts(h, chute.setup.box, chute.setup.params.kn)) {
    const int pieces = 4096;  // the branch vector cut into pieces, each in the bin of its middle
    for (int s = 0; s < pieces; ++s) {
      const double z = c.z_hi + (s + 0.5) / pieces * (c.z_lo - c.z_hi);
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 3; ++k) contact[9 * bins.of(z) + 3 * a + k] += c.f[a] * c.l[k] / pieces;
    }
  }
  double smax = 0;
  for (double s : contact) smax = std::max(smax, std::fabs(s) / vbin);
  ASSERT_GT(smax, 1.0);
  for (int b = 0; b < nb; ++b) {
    EXPECT_NEAR(r.phi[b], vol[b] / vbin, 5e-5) << "bin " << b;
    for (int a = 0; a < 3; ++a) {
      const double u = mass[b] > 0 ? mom[3 * b + a] / mass[b] : 0.0;
      EXPECT_NEAR(r.u[3 * b + a], u, 1e-12);
      for (int c = 0; c < 3; ++c) {
        const double uc = mass[b] > 0 ? mom[3 * b + c] / mass[b] : 0.0;
        const double kin = (mvv[9 * b + 3 * a + c] - mass[b] * u * uc) / vbin;
        EXPECT_NEAR(r.stress_kinetic[9 * b + 3 * a + c], kin, 1e-12 + 1e-10 * std::fabs(kin));
        EXPECT_NEAR(r.stress[9 * b + 3 * a + c] - kin, contact[9 * b + 3 * a + c] / vbin, 2e-3 * smax) << "bin " << b;
      }
    }
    if (mass[b] > 0) {
      double v2 = 0, u2 = 0;
      for (int a = 0; a < 3; ++a) { v2 += mvv[9 * b + 4 * a]; u2 += std::pow(mom[3 * b + a] / mass[b], 2); }
      EXPECT_NEAR(r.temperature[b], (v2 / mass[b] - u2) / 3, 1e-12);
    }
  }
}

// Every lag, each level over the origins it sees (samples b - 1, 2b - 1, ... for block b).
TYPED_TEST(Analysis, ForceCorrelationMatchesBruteForceAtEveryLag) {
  ElasticChute<TypeParam> chute;
  AnalysisSpec spec;
  spec.force_every = 10;
  spec.force = MultipleTauSpec{8, 2, 4};  // lags up to 56 samples
  SampleView<TypeParam> view = chute.advance(spec.force_every);
  ForceCorrelationObserver<TypeParam> obs(spec, view, chute.setup.dt, 300);
  std::vector<std::map<std::uint64_t, BruteContact>> series;
  for (int s = 0; s < 96; ++s) {
    if (s) view = chute.advance(spec.force_every);
    obs.sample(view);
    series.push_back(brute_contacts(chute.host(), chute.setup.box, chute.setup.params.kn));
  }
  auto correlation = [&](long lag, long block) {
    double sum = 0;
    long origins = 0;
    for (long t = block - 1 + lag; t < long(series.size()); t += block, ++origins)
      for (const auto& [key, c] : series[t]) {
        const auto old = series[t - lag].find(key);
        if (old != series[t - lag].end())
          for (int a = 0; a < 3; ++a) sum += c.f[a] * old->second.f[a];
      }
    return sum / double(origins);
  };
  const auto lags = obs.correlator().lags();
  const auto total = obs.correlator().normalised(0), normal = obs.correlator().normalised(1);
  ASSERT_EQ(lags.back(), 56);
  bool decorrelated = false;
  for (std::size_t k = 0; k < lags.size(); ++k) {
    long block = 1;
    while (lags[k] >= spec.force.points * block) block *= spec.force.combine;
    const double expected = correlation(lags[k], block) / correlation(0, 1);
    EXPECT_NEAR(total[k], expected, 2e-5) << "lag " << lags[k];  // forces stored as 16-bit integers
    EXPECT_NEAR(normal[k], expected, 2e-5) << "lag " << lags[k];  // frictionless: all force is normal
    decorrelated |= expected < 0.9;
  }
  EXPECT_TRUE(decorrelated) << "the test should see contacts change";
}

TYPED_TEST(Analysis, DisplacementsAndVelocityCorrelationsMatchBruteForce) {
  ElasticChute<TypeParam> chute;
  AnalysisSpec spec;
  spec.correlate_every = 10;
  const int samples = 80;
  SampleView<TypeParam> view = chute.advance(spec.correlate_every);
  DynamicsObserver<TypeParam> obs(spec, view, chute.setup.dt);
  const DepthBins bins = obs.bins();
  const double dts = spec.correlate_every * chute.setup.dt, ly = chute.setup.box.length(1);
  // (sample, gid) -> x non-affine, y, z, v_x - u_x(z), v_y, v_z
  std::vector<std::map<std::int64_t, std::array<double, 6>>> series;
  std::map<std::int64_t, double> xna;
  for (int s = 0; s < samples; ++s) {
    if (s) view = chute.advance(spec.correlate_every);
    obs.sample(view);
    const HostParticles h = chute.host();
    std::vector<double> m(bins.count), p(bins.count);
    for (int i = 0; i < h.n; ++i)
      if (h.flag(i) != Frozen) { m[bins.of(h.x(i, 2))] += h.mass(i); p[bins.of(h.x(i, 2))] += h.mass(i) * h.v(i, 0); }
    std::map<std::int64_t, std::array<double, 6>> row;
    for (int i = 0; i < h.n; ++i) {
      if (h.flag(i) == Frozen) continue;
      const int b = bins.of(h.x(i, 2));
      const double dvx = h.v(i, 0) - p[b] / m[b];
      row[h.gid(i)] = {xna[h.gid(i)], h.x(i, 1) + h.image(i, 1) * ly, h.x(i, 2), dvx, h.v(i, 1), h.v(i, 2)};
      xna[h.gid(i)] += dvx * dts;
    }
    series.push_back(row);
  }
  auto brute = [&](std::size_t lag, int comp, bool square) {
    double sum = 0;
    long n = 0;
    for (std::size_t t = lag; t < series.size(); ++t)
      for (const auto& [gid, now] : series[t]) {
        const double a = now[comp], b = series[t - lag].at(gid)[comp];
        sum += square ? (a - b) * (a - b) : a * b;
        ++n;
      }
    return sum / n;
  };
  // C(t) beyond level 0: block velocities from the displacements at the ends of blocks of B.
  auto brute_blocks = [&](long lag, long b, int comp) {
    const long values = long(series.size()) / b;
    auto velocity = [&](long k, std::int64_t gid) { return (series[(k + 1) * b - 1].at(gid)[comp] - series[k * b - 1].at(gid)[comp]) / (b * dts); };
    double sum = 0;
    long n = 0;
    for (long k = lag / b + 1; k < values; ++k)  // the level's values: samples b - 1, 2b - 1, ...
      for (const auto& [gid, now] : series[k * b]) { sum += velocity(k, gid) * velocity(k - lag / b, gid); ++n; }
    return sum / n;
  };
  const auto& corr = obs.correlator();
  const int p = spec.displacement.points, m = spec.displacement.combine;
  const auto msd_lags = corr.msd_lags(), vacf_lags = corr.vacf_lags();
  int blocks_checked = 0;
  for (int c = 0; c < 3; ++c) {
    const auto msd = corr.msd(c), vacf = corr.vacf(c);
    for (std::size_t k = 0; k < msd_lags.size() && msd_lags[k] < p; ++k) {
      const double e_msd = brute(msd_lags[k], c, true);
      EXPECT_NEAR(msd[k], e_msd, 1e-5 * e_msd + 1e-12) << "MSD " << "xyz"[c] << " lag " << msd_lags[k];
    }
    const double c0 = brute(0, 3 + c, false);
    for (std::size_t k = 0; k < vacf_lags.size(); ++k) {
      long b = 1;
      for (long lag = vacf_lags[k]; lag >= p; lag /= m) b *= m;
      const double expected = b == 1 ? brute(vacf_lags[k], 3 + c, false) : brute_blocks(vacf_lags[k], b, c);
      EXPECT_NEAR(vacf[k], expected, 1e-4 * c0) << "C " << "xyz"[c] << " lag " << vacf_lags[k] << " block " << b;
      blocks_checked += b > 1;
    }
  }
  EXPECT_GE(blocks_checked, 3 * 6);    // levels 1 (lags 8, 10, 12) and 2 (16 .. 24), 3 (32, 40, 48)
  EXPECT_GT(corr.msd(2)[p - 1], 1e-7);  // the particles did move
}

}  // namespace repose::test

namespace repose::test {

TYPED_TEST(Analysis, StaticPileStressCarriesTheWeightAbove) {
  // Momentum balance: in a pile at rest, sigma_zz averaged over a bin equals the weight per area
  // of the flowing particles whose centres lie above each plane of the bin (method of planes),
  // with the paper's frictional, damped law and the base contacts carrying the load. The pile
  // still rings a little, so both sides are averaged over 40 samples (2 tau).
  const Scene& scene = settled_chute();
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  s.gravity = {1.0, 0.0};
  auto engine = make_engine<TypeParam>(s, scene.particles);
  engine->run(500, true);
  auto view = [&] { return dynamic_cast<SampleSource<TypeParam>&>(*engine).sample_view(); };
  AnalysisSpec spec;
  spec.bin_width = 0.5;
  ProfileObserver<TypeParam> obs(spec, view());
  const DepthBins bins = obs.bins();
  const double area = s.box.length(0) * s.box.length(1);
  std::vector<double> expected(bins.count);
  double base_top = -1e9, top = -1e9;
  const int samples = 40, planes = 100;
  for (int k = 0; k < samples; ++k) {
    if (k) engine->run(500, true);
    obs.sample(view());
    const HostParticles h = engine->host_state();
    std::vector<double> z;
    for (int i = 0; i < h.n; ++i) {
      if (h.flag(i) == Frozen) base_top = std::max(base_top, h.x(i, 2));
      else { top = std::max(top, h.x(i, 2)); z.push_back(h.x(i, 2)); ASSERT_DOUBLE_EQ(h.mass(i), h.mass(0)); }
    }
    std::sort(z.begin(), z.end());  // unit masses: the weight above z counts the centres above it
    for (int b = 0; b < bins.count; ++b)
      for (int q = 0; q < planes; ++q) {
        const double zq = bins.lo(b) + (q + 0.5) * bins.width / planes;
        const double above = double(z.end() - std::upper_bound(z.begin(), z.end(), zq));
        expected[b] += above * h.mass(0) * s.gravity.g / area / (planes * samples);
      }
  }
  const DepthProfiles r = obs.result();
  int checked = 0;
  for (int b = 0; b < bins.count; ++b) {
    if (bins.lo(b) < base_top + 1.0 || bins.lo(b) + bins.width > top - 1.0) continue;
    EXPECT_NEAR(r.stress[9 * b + 8], expected[b], 0.01 * expected[b] + 0.02) << "bin at z = " << bins.centre(b);
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

}  // namespace repose::test
