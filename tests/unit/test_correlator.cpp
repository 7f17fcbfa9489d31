// The multiple-tau correlator against brute-force O(T^2) correlation of stored signals, and
// against the exact MSD and velocity autocorrelation of ballistic and diffusive motion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "Backends.hpp"
#include "analysis/AnalysisSpec.hpp"
#include "analysis/DisplacementCorrelator.hpp"
#include "analysis/ParticleCorrelator.hpp"

namespace repose::test {

template <class Space>
class Correlator : public ::testing::Test {};
TYPED_TEST_SUITE(Correlator, Backends, BackendName);

// signal[t][i]: T samples of `items` scalar signals.
using Series = std::vector<std::vector<double>>;

template <class Space>
ParticleCorrelator<Space> correlate(const Series& s, const MultipleTauSpec& spec, CorrelationKind kind) {
  const int items = int(s[0].size());
  ParticleCorrelator<Space> c(spec, kind, items, 1);
  typename ParticleCorrelator<Space>::Signal sig("sig", items, 1);
  auto h = Kokkos::create_mirror_view(sig);
  for (const auto& row : s) {
    for (int i = 0; i < items; ++i) h(i, 0) = row[i];
    Kokkos::deep_copy(sig, h);
    c.push(sig);
  }
  return c;
}

double brute_force(const Series& s, long lag, CorrelationKind kind) {
  double sum = 0;
  long n = 0;
  for (std::size_t t = lag; t < s.size(); ++t)
    for (std::size_t i = 0; i < s[t].size(); ++i, ++n) {
      const double a = s[t][i], b = s[t - lag][i];
      sum += kind == CorrelationKind::Product ? a * b : (a - b) * (a - b);
    }
  return sum / n;
}

// Brute force over the origins a decimated level sees: multiples of its block b, with both ends
// among the level's values.
double brute_force_decimated(const Series& s, long lag, long b, CorrelationKind kind) {
  double sum = 0;
  long n = 0;
  const long end = long(s.size()) / b * b;
  for (long t = lag; t < end; t += b)
    for (std::size_t i = 0; i < s[t].size(); ++i, ++n) {
      const double x = s[t][i], y = s[t - lag][i];
      sum += kind == CorrelationKind::Product ? x * y : (x - y) * (x - y);
    }
  return sum / n;
}

long block_of(long lag, const MultipleTauSpec& spec) {
  long b = 1;
  for (; lag >= spec.points; lag /= spec.combine) b *= spec.combine;
  return b;
}

// Smooth signals: white noise filtered with a Gaussian of width 30 samples (correlation time ~60).
Series smooth(int samples, int items, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  const int w = 30, half = 4 * w;
  std::vector<double> kernel(2 * half + 1);
  for (int k = -half; k <= half; ++k) kernel[k + half] = std::exp(-0.5 * double(k * k) / (w * w)) / std::sqrt(w);
  Series s(samples, std::vector<double>(items));
  std::vector<double> noise(samples + 2 * half);
  for (int i = 0; i < items; ++i) {
    for (double& x : noise) x = gauss(rng);
    for (int t = 0; t < samples; ++t)
      for (int k = 0; k <= 2 * half; ++k) s[t][i] += kernel[k] * noise[t + k];
  }
  return s;
}

TYPED_TEST(Correlator, ExactBelowPointsAndWithinOnePercentBeyondForSmoothSignals) {
  const Series s = smooth(4096, 200, 3);
  const double scale = brute_force(s, 0, CorrelationKind::Product);  // C(0): the signal's variance
  for (const auto kind : {CorrelationKind::Product, CorrelationKind::SquareDifference}) {
    for (const bool average : {true, false}) {
      MultipleTauSpec spec;
      spec.levels = 9;
      spec.average = average;
      const auto c = correlate<TypeParam>(s, spec, kind);
      const auto lags = c.lags();
      const auto values = c.values(0);
      ASSERT_EQ(lags.front(), 0);
      EXPECT_GE(lags.back(), 2000);
      for (std::size_t k = 0; k < lags.size(); ++k) {
        const long b = block_of(lags[k], spec);
        if (lags[k] < spec.points) EXPECT_NEAR(values[k], brute_force(s, lags[k], kind), 1e-6 * scale) << "lag " << lags[k];
        else if (!average)  // a decimated level is the plain estimator over its own origins
          EXPECT_NEAR(values[k], brute_force_decimated(s, lags[k], b, kind), 1e-6 * scale) << "lag " << lags[k];
        else if (kind == CorrelationKind::Product && lags[k] <= 1024)
          // Block averages: within 1% of C(0) while a quarter of the run is left. (Averaged
          // positions shrink an MSD by ~B^2/12 |C''(0)|, so MSDs are decimated by default.)
          EXPECT_NEAR(values[k], brute_force(s, lags[k], kind), 1e-2 * scale) << "lag " << lags[k];
      }
    }
  }
}

TYPED_TEST(Correlator, BallisticMotionIsExactAtEveryLag) {
  // z = z0 + v t: MSD = <v^2> t^2 and C(t) = <v^2>, also for block averages (they are linear too).
  const int items = 64, samples = 3000;
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<double> v(items);
  double v2 = 0;
  for (double& x : v) { x = 0.01 * gauss(rng); v2 += x * x / items; }
  Series pos(samples, std::vector<double>(items)), vel = pos;
  for (int t = 0; t < samples; ++t)
    for (int i = 0; i < items; ++i) { pos[t][i] = v[i] * t; vel[t][i] = v[i]; }
  for (const bool average : {true, false}) {
    MultipleTauSpec spec;
    spec.average = average;
    const auto msd = correlate<TypeParam>(pos, spec, CorrelationKind::SquareDifference);
    const auto vacf = correlate<TypeParam>(vel, spec, CorrelationKind::Product);
    const auto lags = msd.lags();
    for (std::size_t k = 0; k < lags.size(); ++k) {
      const double t = double(lags[k]);
      EXPECT_NEAR(msd.values(0)[k], v2 * t * t, 2e-6 * v2 * t * t + 1e-12) << "lag " << t;
      EXPECT_NEAR(vacf.values(0)[k], v2, 1e-6 * v2);
    }
  }
}

TYPED_TEST(Correlator, DiffusiveMotionMatchesTheEstimatorsExpectation) {
  // A random walk with unit Gaussian steps: MSD(t) = t. Decimated levels are unbiased; averaging
  // blocks of B samples gives E = t - (B^2 - 1) / (3 B) exactly (Brownian block means).
  // C(t) of the steps (white noise): 1 at t = 0, 0 after.
  const int items = 4000, samples = 2048;
  std::mt19937 rng(9);
  std::normal_distribution<double> gauss(0, 1);
  Series pos(samples, std::vector<double>(items)), step = pos;
  for (int t = 0; t < samples; ++t)
    for (int i = 0; i < items; ++i) {
      step[t][i] = gauss(rng);
      pos[t][i] = (t ? pos[t - 1][i] : 0.0) + step[t][i];
    }
  for (const bool average : {true, false}) {
    MultipleTauSpec spec;
    spec.levels = 7;
    spec.average = average;
    const auto msd = correlate<TypeParam>(pos, spec, CorrelationKind::SquareDifference);
    const auto lags = msd.lags();
    const auto values = msd.values(0);
    for (std::size_t k = 1; k < lags.size(); ++k) {
      const double b = double(block_of(lags[k], spec));
      const double expected = average ? lags[k] - (b * b - 1) / (3 * b) : double(lags[k]);
      const double origins = double(items) * (samples - lags[k]) / b;
      const double sigma = expected * std::sqrt(2.0 / origins) * std::sqrt(double(lags[k]) / b + 1);
      EXPECT_NEAR(values[k], expected, 4 * sigma + 1e-6 * expected) << "lag " << lags[k] << (average ? " averaged" : " decimated");
    }
  }
  const auto vacf = correlate<TypeParam>(step, MultipleTauSpec{}, CorrelationKind::Product);
  const auto values = vacf.values(0);
  EXPECT_NEAR(values[0], 1.0, 0.01);
  for (std::size_t k = 1; k < 16; ++k) EXPECT_NEAR(values[k], 0.0, 0.01);
}

// Feeds displacements and velocities (one component) to a DisplacementCorrelator, dt_sample = 1.
template <class Space>
DisplacementCorrelator<Space> correlate_dynamics(const Series& pos, const Series& vel, const MultipleTauSpec& spec) {
  const int items = int(pos[0].size());
  DisplacementCorrelator<Space> c(spec, items, 1, 1.0);
  typename DisplacementCorrelator<Space>::Signal d("d", items, 1), v("v", items, 1);
  auto dh = Kokkos::create_mirror_view(d);
  auto vh = Kokkos::create_mirror_view(v);
  for (std::size_t t = 0; t < pos.size(); ++t) {
    for (int i = 0; i < items; ++i) { dh(i, 0) = pos[t][i]; vh(i, 0) = vel[t][i]; }
    Kokkos::deep_copy(d, dh);
    Kokkos::deep_copy(v, vh);
    c.push(d, v);
  }
  return c;
}

// The analysis defaults (p = 8, m = 2) on smooth sampled velocities whose displacement is their
// rectangle-rule integral: each block velocity is then the mean of the block's samples, so C(t)
// equals the brute-force correlation of aligned block means, and lies within 1% of C(0) of the
// plain C(t); the MSD is the decimated estimator.
TYPED_TEST(Correlator, BlockVelocitiesFromDisplacementsAreBlockMeans) {
  const Series vel = smooth(4096, 200, 7);
  Series pos(vel.size(), std::vector<double>(vel[0].size(), 0.0));
  for (std::size_t t = 1; t < vel.size(); ++t)
    for (std::size_t i = 0; i < vel[t].size(); ++i) pos[t][i] = pos[t - 1][i] + vel[t - 1][i];
  const MultipleTauSpec spec = AnalysisSpec{}.displacement;
  const auto c = correlate_dynamics<TypeParam>(pos, vel, spec);
  const double scale = brute_force(vel, 0, CorrelationKind::Product);
  // Means of the blocks [k b, (k + 1) b), correlated over the origins the level sees.
  auto block_means = [&](long lag, long b) {
    const long values = long(vel.size()) / b;
    auto mean = [&](long k, std::size_t i) { return (pos[k * b][i] - pos[(k - 1) * b][i]) / double(b); };
    double sum = 0;
    long n = 0;
    for (long k = lag / b + 1; k < values; ++k)
      for (std::size_t i = 0; i < vel[0].size(); ++i, ++n) sum += mean(k, i) * mean(k - lag / b, i);
    return sum / n;
  };
  const auto lags = c.vacf_lags();
  const auto values = c.vacf(0);
  EXPECT_EQ(lags.back(), (spec.points - 2) * 256);  // the longest block lag, (p - 2) m^(L - 1)
  for (std::size_t k = 0; k < lags.size(); ++k) {
    const long b = block_of(lags[k], spec);
    const double exact = b == 1 ? brute_force(vel, lags[k], CorrelationKind::Product) : block_means(lags[k], b);
    EXPECT_NEAR(values[k], exact, 1e-5 * scale) << "lag " << lags[k];
    if (lags[k] <= 1024) EXPECT_NEAR(values[k], brute_force(vel, lags[k], CorrelationKind::Product), 1e-2 * scale) << "lag " << lags[k];
  }
  const auto msd_lags = c.msd_lags();
  for (std::size_t k = 0; k < msd_lags.size(); ++k) {
    const double exact = brute_force_decimated(pos, msd_lags[k], block_of(msd_lags[k], spec), CorrelationKind::SquareDifference);
    EXPECT_NEAR(c.msd(0)[k], exact, 1e-5 * exact) << "lag " << msd_lags[k];
  }
}

// Continuous motion: x = (A / w) sin(w t + phi), v = A cos(w t + phi), phases evenly spread over
// the items. Exactly, C(t) = A^2 / 2 cos(w t) at level 0, and a block of b samples averages v over
// its duration, so C = A^2 / 2 cos(w t) sinc^2(w b / 2) there.
TYPED_TEST(Correlator, BlockVelocitiesOfAHarmonicMotionMatchTheClosedForm) {
  const int items = 12, samples = 3000;
  const double a = 1.0, w = 2 * M_PI / 700;
  Series pos(samples, std::vector<double>(items)), vel = pos;
  for (int t = 0; t < samples; ++t)
    for (int i = 0; i < items; ++i) {
      const double phase = w * t + 2 * M_PI * i / items;
      pos[t][i] = a / w * std::sin(phase);
      vel[t][i] = a * std::cos(phase);
    }
  const MultipleTauSpec spec{8, 4, 5, false};  // m = 4: wide blocks, a strong sinc
  const auto c = correlate_dynamics<TypeParam>(pos, vel, spec);
  const auto lags = c.vacf_lags();
  const auto values = c.vacf(0);
  ASSERT_GE(lags.back(), 1000);
  for (std::size_t k = 0; k < lags.size(); ++k) {
    const double b = double(block_of(lags[k], spec)), x = w * b / 2;
    const double sinc = b == 1 ? 1.0 : std::sin(x) / x;
    EXPECT_NEAR(values[k], a * a / 2 * std::cos(w * lags[k]) * sinc * sinc, 1e-5) << "lag " << lags[k];
  }
}

}  // namespace repose::test
