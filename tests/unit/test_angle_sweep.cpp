// The sweep's steadiness criterion against its closed form: a flow whose kinetic energy falls by
// a fraction r per window changes by r between windows and by 1 - (1 - r)^(span - 1) across the
// span, so it is steady only when that is below the tolerance; a flat, fluctuating one is steady.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/AngleSweep.hpp"

namespace repose::test {

std::vector<double> decaying(double r, int n) {
  std::vector<double> m(n);
  for (int k = 0; k < n; ++k) m[k] = 0.5 * std::pow(1 - r, k);
  return m;
}

TEST(SweepSteadiness, ASlowlyDeceleratingFlowIsNotSteadyAcrossTheSpan) {
  const double tol = 0.05;
  for (double r : {0.001, 0.004, 0.008, 0.015, 0.03, 0.045})
    for (int span : {3, 5, 10, 20}) {
      const bool expected = 1 - std::pow(1 - r, span - 1) < tol;
      EXPECT_EQ(kinetic_energy_steady(decaying(r, span + 4), span, tol), expected) << "r " << r << " span " << span;
    }
  // Faster than the tolerance per window: never steady, whatever the span.
  EXPECT_FALSE(kinetic_energy_steady(decaying(0.06, 30), 3, tol));
}

TEST(SweepSteadiness, AFlatFluctuatingFlowIsSteady) {
  std::vector<double> m;
  for (int k = 0; k < 40; ++k) m.push_back(0.74 * (1 + 0.02 * std::sin(1.7 * k)));
  for (int span : {3, 10, 40}) EXPECT_TRUE(kinetic_energy_steady(m, span, 0.05)) << span;
  // Too few windows for the span: not yet.
  EXPECT_FALSE(kinetic_energy_steady(std::vector<double>(m.begin(), m.begin() + 9), 10, 0.05));
}

}  // namespace repose::test
