#pragma once
// What the analysis stage measures and how often ([analysis] in the run configuration,
// docs/config.md). Intervals are in time steps; 0 switches an observer off.
#include "analysis/MultipleTauSchedule.hpp"

namespace repose {

struct AnalysisSpec {
  bool enabled = true;
  // MSD and velocity autocorrelation, per flowing particle (analysis/DynamicsObserver.hpp).
  int correlate_every = 100;
  // Both from one store of decimated displacements (analysis/DisplacementCorrelator.hpp),
  // longest lag 7 x 2^14 samples (1147 tau at correlate_every = 100, dt = 1e-4); levels >= 7
  // (lags >= 512 samples, 5.1 tau) over every 8th flowing particle: 4 bytes x 3 components x
  // (2p + 6 (p - p/m) + 8 (p - p/m) / 8) = 528 bytes per particle (864 unthinned).
  MultipleTauSpec displacement{8, 2, 15, 7, 8};
  // Distinct contact force-force correlation F(t) (analysis/ForceCorrelationObserver.hpp): a
  // compact store of p + (levels - 1)(p - p/m) = 20 decimated contact lists, 20 bytes per contact,
  // longest lag 3 x 2^8 samples (15.4 tau); levels >= 4 (lags >= 32 samples, 0.64 tau) keep one
  // pair in 8: 10 + 10 / 8 full lists' worth (about 380 bytes per flowing particle at 24 degrees).
  int force_every = 200;
  MultipleTauSpec force{4, 2, 9, 4, 8};
  // P(f) (analysis/ForceDistributionObserver.hpp): f = f_n / <f_n> of the configuration.
  int pf_every = 1000;
  double pf_max = 8.0;
  int pf_bins = 160;
  double z_high = 3.5, z_low = 2.0;
  // Depth profiles (analysis/ProfileObserver.hpp) and the bins C_x and the x-MSD take u_x(z) from.
  int profile_every = 1000;
  double bin_width = 1.0;
  // Contact-network snapshots (analysis/NetworkObserver.hpp).
  int network_every = 0;
};

}  // namespace repose
