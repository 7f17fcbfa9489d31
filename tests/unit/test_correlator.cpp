// The multiple-tau stores against brute-force O(T^2) correlation of stored signals: the MSD and
// C(t) (analysis/DisplacementCorrelator.hpp), also against the exact MSD and velocity
// autocorrelation of ballistic, diffusive and harmonic motion; and F(t)'s correlation of sparse
// pair lists (analysis/PairCorrelator.hpp), with pairs entering and leaving contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "Backends.hpp"
#include "analysis/AnalysisSpec.hpp"
#include "analysis/DisplacementCorrelator.hpp"
#include "analysis/PairCorrelator.hpp"

namespace repose::test {

template <class Space>
class Correlator : public ::testing::Test {};
TYPED_TEST_SUITE(Correlator, Backends, BackendName);

// signal[t][i]: T samples of `items` scalar signals.
using Series = std::vector<std::vector<double>>;

// Feeds displacements and velocities (one component) to the store, dt_sample = 1.
template <class Space>
DisplacementCorrelator<Space> correlate(const Series& pos, const Series& vel, const MultipleTauSpec& spec) {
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

// The displacement as the rectangle-rule integral of the sampled velocity (dt_sample = 1).
Series integral(const Series& vel) {
  Series pos(vel.size(), std::vector<double>(vel[0].size(), 0.0));
  for (std::size_t t = 1; t < vel.size(); ++t)
    for (std::size_t i = 0; i < vel[t].size(); ++i) pos[t][i] = pos[t - 1][i] + vel[t - 1][i];
  return pos;
}

// Plain estimators over every origin (and over the items i % thin == 0).
double product(const Series& s, long lag, long thin = 1) {
  double sum = 0;
  long n = 0;
  for (std::size_t t = lag; t < s.size(); ++t)
    for (std::size_t i = 0; i < s[t].size(); i += thin, ++n) sum += s[t][i] * s[t - lag][i];
  return sum / n;
}

// The block of the level a lag belongs to: m^l.
long block_of(long lag, const MultipleTauSpec& spec) {
  long b = 1;
  for (; lag >= spec.points; lag /= spec.combine) b *= spec.combine;
  return b;
}
// Every how many items the level of a lag keeps.
long thin_of(long lag, const MultipleTauSpec& spec) {
  int level = 0;
  for (long b = block_of(lag, spec); b > 1; b /= spec.combine) ++level;
  return spec.thinned(level) ? spec.thin : 1;
}

// What a decimated level of block b sees: the samples b - 1, 2b - 1, ... (the last of each group).
// The MSD over those origins, and the correlation of block displacements over b.
double decimated_msd(const Series& s, long lag, long b, long thin = 1) {
  double sum = 0;
  long n = 0;
  for (long t = b - 1 + lag; t < long(s.size()); t += b)
    for (std::size_t i = 0; i < s[t].size(); i += thin, ++n) sum += (s[t][i] - s[t - lag][i]) * (s[t][i] - s[t - lag][i]);
  return sum / n;
}
double block_velocities(const Series& pos, long lag, long b, long thin = 1) {
  double sum = 0;
  long n = 0;
  auto velocity = [&](long t, std::size_t i) { return (pos[t][i] - pos[t - b][i]) / double(b); };
  for (long t = b - 1 + lag + b; t < long(pos.size()); t += b)
    for (std::size_t i = 0; i < pos[t].size(); i += thin, ++n) sum += velocity(t, i) * velocity(t - lag, i);
  return sum / n;
}
// What the store gives at a lag: the plain estimator below p, else the decimated one, each over
// the items the lag's level keeps.
double expected_msd(const Series& pos, long lag, const MultipleTauSpec& spec) {
  return decimated_msd(pos, lag, block_of(lag, spec), thin_of(lag, spec));
}
double expected_vacf(const Series& pos, const Series& vel, long lag, const MultipleTauSpec& spec) {
  const long b = block_of(lag, spec), thin = thin_of(lag, spec);
  return b == 1 ? product(vel, lag, thin) : block_velocities(pos, lag, b, thin);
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

// The analysis defaults on smooth sampled velocities whose displacement is their rectangle-rule
// integral: C(t) equals the brute-force correlation of the block means exactly (and the plain
// estimator below p), and lies within 1% of C(0) of the plain C(t) beyond; the MSD is the
// decimated estimator at every lag; the thinned levels (lags >= 512) are those of every 8th item.
TYPED_TEST(Correlator, ExactAgainstBruteForceAndWithinOnePercentForSmoothSignals) {
  const Series vel = smooth(4096, 200, 7), pos = integral(vel);
  MultipleTauSpec unthinned = AnalysisSpec{}.displacement;
  unthinned.thin = 1;
  for (const MultipleTauSpec spec : {AnalysisSpec{}.displacement, unthinned}) {
    const auto c = correlate<TypeParam>(pos, vel, spec);
    const double scale = product(vel, 0);
    const auto lags = c.vacf_lags();
    const auto values = c.vacf(0);
    ASSERT_EQ(lags.front(), 0);
    EXPECT_GE(lags.back(), 2000);
    ASSERT_EQ(thin_of(512, spec), spec.thin);
    ASSERT_EQ(thin_of(511, spec), 1);
    for (std::size_t k = 0; k < lags.size(); ++k) {
      EXPECT_NEAR(values[k], expected_vacf(pos, vel, lags[k], spec), 1e-5 * scale) << "thin " << spec.thin << " lag " << lags[k];
      // (the block bias, on all 200 items: thinned lags average 25, too few for a 1% check)
      if (lags[k] <= 1024 && spec.thin == 1) EXPECT_NEAR(values[k], product(vel, lags[k]), 1e-2 * scale) << "lag " << lags[k];
    }
    const auto msd_lags = c.msd_lags();
    const auto msd = c.msd(0);
    EXPECT_GE(msd_lags.back(), 2000);
    for (std::size_t k = 0; k < msd_lags.size() && msd_lags[k] < long(pos.size()); ++k) {
      const double exact = expected_msd(pos, msd_lags[k], spec);
      EXPECT_NEAR(msd[k], exact, 1e-5 * exact) << "thin " << spec.thin << " lag " << msd_lags[k];
    }
  }
}

// Other p, m and thinning: the same exactness, and the store's size: p + (L - 1)(p - p/m) values
// per component and item (+ p sampled velocities), the thinned levels' for 1 item in `thin`.
TYPED_TEST(Correlator, OtherPointsAndCombineAreExactToo) {
  const Series vel = smooth(3000, 41, 11), pos = integral(vel);
  for (const MultipleTauSpec spec : {MultipleTauSpec{16, 2, 6}, MultipleTauSpec{12, 4, 4}, MultipleTauSpec{6, 3, 5},
                                     MultipleTauSpec{8, 2, 9, 3, 4}, MultipleTauSpec{6, 3, 5, 1, 3}}) {
    const auto c = correlate<TypeParam>(pos, vel, spec);
    const std::size_t q = spec.points - spec.points / spec.combine, items = 41, kept = (items + spec.thin - 1) / spec.thin;
    const int full = spec.first_thinned();
    EXPECT_EQ(c.bytes(), sizeof(float) * (items * (2 * spec.points + (full - 1) * q) + kept * (spec.levels - full) * q));
    const std::string what = "p " + std::to_string(spec.points) + " m " + std::to_string(spec.combine) + " thin " + std::to_string(spec.thin);
    const auto lags = c.msd_lags();
    const auto msd = c.msd(0);
    for (std::size_t k = 0; k < lags.size(); ++k) {
      const double exact = expected_msd(pos, lags[k], spec);
      EXPECT_NEAR(msd[k], exact, 1e-5 * exact) << what << " lag " << lags[k];
    }
    const auto vlags = c.vacf_lags();
    const auto vacf = c.vacf(0);
    for (std::size_t k = 0; k < vlags.size(); ++k)
      EXPECT_NEAR(vacf[k], expected_vacf(pos, vel, vlags[k], spec), 1e-5 * product(vel, 0)) << what << " lag " << vlags[k];
  }
}

TYPED_TEST(Correlator, BallisticMotionIsExactAtEveryLag) {
  // z = v t: MSD = <v^2> t^2 and C(t) = <v^2> (a block velocity of a uniform motion is v), <v^2>
  // over the items the lag's level keeps.
  const int items = 64, samples = 3000;
  const MultipleTauSpec spec = AnalysisSpec{}.displacement;
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<double> v(items);
  for (double& x : v) x = 0.01 * gauss(rng);
  const auto v2 = [&](long lag) {
    double sum = 0, n = 0;
    for (int i = 0; i < items; i += int(thin_of(lag, spec)), ++n) sum += v[i] * v[i];
    return sum / n;
  };
  Series pos(samples, std::vector<double>(items)), vel = pos;
  for (int t = 0; t < samples; ++t)
    for (int i = 0; i < items; ++i) { pos[t][i] = v[i] * t; vel[t][i] = v[i]; }
  const auto c = correlate<TypeParam>(pos, vel, spec);
  const auto lags = c.msd_lags();
  for (std::size_t k = 0; k < lags.size(); ++k) {
    const double t = double(lags[k]);
    EXPECT_NEAR(c.msd(0)[k], v2(lags[k]) * t * t, 2e-6 * v2(lags[k]) * t * t + 1e-12) << "lag " << t;
  }
  const auto vlags = c.vacf_lags();
  for (std::size_t k = 0; k < vlags.size(); ++k) EXPECT_NEAR(c.vacf(0)[k], v2(vlags[k]), 1e-5 * v2(vlags[k])) << "lag " << vlags[k];
}

TYPED_TEST(Correlator, DiffusiveMotionMatchesTheEstimatorsExpectation) {
  // A random walk with unit Gaussian steps: MSD(t) = t at every lag (decimation is unbiased).
  // C(t) of the steps (white noise): 1 at t = 0, 0 after, also between block means.
  const int items = 4000, samples = 2048;
  std::mt19937 rng(9);
  std::normal_distribution<double> gauss(0, 1);
  Series step(samples, std::vector<double>(items));
  for (auto& row : step) for (double& x : row) x = gauss(rng);
  const Series pos = integral(step);
  const MultipleTauSpec spec{8, 2, 9};
  const auto c = correlate<TypeParam>(pos, step, spec);
  const auto lags = c.msd_lags();
  const auto values = c.msd(0);
  for (std::size_t k = 1; k < lags.size(); ++k) {
    const double b = double(block_of(lags[k], spec)), expected = double(lags[k]);
    const double origins = double(items) * (samples - lags[k]) / b;
    const double sigma = expected * std::sqrt(2.0 / origins) * std::sqrt(double(lags[k]) / b + 1);
    EXPECT_NEAR(values[k], expected, 4 * sigma + 1e-6 * expected) << "lag " << lags[k];
  }
  const auto vlags = c.vacf_lags();
  const auto vacf = c.vacf(0);
  EXPECT_NEAR(vacf[0], 1.0, 0.01);
  for (std::size_t k = 1; k < vlags.size(); ++k) {
    // A block mean of b unit steps has variance 1/b; the product of two has 1/b^2.
    const double b = double(block_of(vlags[k], spec)), origins = double(items) * (samples - vlags[k]) / b;
    EXPECT_NEAR(vacf[k], 0.0, 5.0 / (b * std::sqrt(origins))) << "lag " << vlags[k];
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
  const MultipleTauSpec spec{8, 4, 5};  // m = 4: wide blocks, a strong sinc
  const auto c = correlate<TypeParam>(pos, vel, spec);
  const auto lags = c.vacf_lags();
  const auto values = c.vacf(0);
  ASSERT_GE(lags.back(), 1000);
  for (std::size_t k = 0; k < lags.size(); ++k) {
    const double b = double(block_of(lags[k], spec)), x = w * b / 2;
    const double sinc = b == 1 ? 1.0 : std::sin(x) / x;
    EXPECT_NEAR(values[k], a * a / 2 * std::cos(w * lags[k]) * sinc * sinc, 1e-5) << "lag " << lags[k];
  }
}

// Sparse pair lists: 300 candidate pairs, each in contact for stretches of random length (mean 40
// samples) and out for others, with a total and a normal force that drift smoothly.
using PairSeries = std::vector<std::map<std::uint64_t, std::array<double, 6>>>;
PairSeries contacts(int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::bernoulli_distribution toggle(1.0 / 40);
  const int pairs = 300;
  std::vector<bool> on(pairs);
  std::vector<std::array<double, 6>> f(pairs);
  PairSeries out(samples);
  for (int t = 0; t < samples; ++t)
    for (int k = 0; k < pairs; ++k) {
      if (toggle(rng)) on[k] = !on[k];
      for (double& x : f[k]) x = 0.95 * x + 0.3 * gauss(rng);
      if (on[k]) out[t][std::uint64_t(k % 17) << 32 | std::uint64_t(1000 + k)] = f[k];
    }
  return out;
}

PairCorrelator::Sample sample_of(const std::map<std::uint64_t, std::array<double, 6>>& row) {
  std::vector<std::uint64_t> keys;
  std::vector<std::array<double, 6>> forces;
  for (const auto& [key, f] : row) { keys.push_back(key); forces.push_back(f); }
  return PairCorrelator::Sample::quantised(keys, forces);
}

// sum over pairs in contact at both ends of f(t) . f(t - lag), part 0 total, 1 normal (over the
// pairs kept by thinning).
double pair_product(const PairSeries& s, long t, long lag, int part, int thin) {
  double sum = 0;
  for (const auto& [key, f] : s[t]) {
    if (thin > 1 && !PairCorrelator::keeps(key, thin)) continue;
    const auto old = s[t - lag].find(key);
    if (old == s[t - lag].end()) continue;
    for (int d = 3 * part; d < 3 * part + 3; ++d) sum += f[d] * old->second[d];
  }
  return sum;
}

// A decimated level of block b sees the samples b - 1, 2b - 1, ...: the plain estimator over them.
double decimated_pairs(const PairSeries& s, long lag, long b, int part, int thin = 1) {
  double sum = 0;
  long n = 0;
  for (long t = b - 1 + lag; t < long(s.size()); t += b, ++n) sum += pair_product(s, t, lag, part, thin);
  return sum / double(n);
}

void expect_pair_correlation(const PairCorrelator& c, const PairSeries& s, const MultipleTauSpec& spec) {
  const auto lags = c.lags();
  ASSERT_EQ(lags.back(), (spec.points - 1) * block_of(lags.back(), spec)) << "the longest lag is reached";
  for (int part = 0; part < 2; ++part) {
    const auto f = c.normalised(part);
    for (std::size_t k = 0; k < lags.size(); ++k) {  // 16-bit forces: exact to ~1e-6 of F(0) here
      const int thin = int(thin_of(lags[k], spec));  // a thinned level: over its pairs, by their own F(0)
      EXPECT_NEAR(f[k], decimated_pairs(s, lags[k], block_of(lags[k], spec), part, thin) / decimated_pairs(s, 0, 1, part, thin), 2e-5)
          << "p " << spec.points << " m " << spec.combine << " thin " << thin << " part " << part << " lag " << lags[k];
    }
  }
}

TEST(PairCorrelatorTest, ExactAgainstBruteForceAtEveryLag) {
  const PairSeries s = contacts(1500, 3);
  for (const MultipleTauSpec spec : {AnalysisSpec{}.force, MultipleTauSpec{16, 2, 5}, MultipleTauSpec{12, 4, 3}, MultipleTauSpec{6, 3, 4},
                                     MultipleTauSpec{6, 3, 4, 1, 2}}) {
    PairCorrelator c(spec);
    std::size_t most = 0, most_kept = 0;
    for (const auto& row : s) {
      c.push(sample_of(row));
      most = std::max(most, row.size());
      most_kept = std::max<std::size_t>(most_kept, std::count_if(row.begin(), row.end(), [&](const auto& kv) { return PairCorrelator::keeps(kv.first, spec.thin); }));
    }
    expect_pair_correlation(c, s, spec);
    const std::size_t q = spec.points - spec.points / spec.combine, full = spec.points + (spec.first_thinned() - 1) * q;
    const std::size_t thinned = (spec.levels - spec.first_thinned()) * q;
    EXPECT_LE(c.bytes(), full * (most * 20 + 16) + thinned * (most_kept * 20 + 16))
        << "the compact store keeps p + (L - 1)(p - p/m) lists, the thinned levels' of the kept pairs only";
    if (spec.thin > 1) {  // about 1 pair in thin
      EXPECT_LT(most_kept * spec.thin, 2 * most);
      EXPECT_GT(2 * most_kept * spec.thin, most);
    }
  }
}

TEST(PairCorrelatorTest, ACheckpointInTheMiddleChangesNothing) {
  const PairSeries s = contacts(1100, 4);
  const MultipleTauSpec spec = AnalysisSpec{}.force;
  PairCorrelator first(spec);
  for (std::size_t t = 0; t < 437; ++t) first.push(sample_of(s[t]));
  const std::string path = "pair_correlator_checkpoint.h5";
  { Hdf5File out(path); first.save(out, "/c"); }
  PairCorrelator resumed(spec);
  resumed.load(Hdf5Reader(path), "/c");
  for (std::size_t t = 437; t < s.size(); ++t) resumed.push(sample_of(s[t]));
  expect_pair_correlation(resumed, s, spec);
  std::remove(path.c_str());
}

}  // namespace repose::test
