#pragma once
// Mean squared displacement and velocity autocorrelation from one multiple-tau store of
// decimated displacements, so that C(t) reaches the MSD's longest lag for almost no memory.
//   MSD(t)  = <(r(t0 + t) - r(t0))^2>, every level (decimated: unbiased for diffusion).
//   C(t)    = <v(t0 + t) v(t0)>: level 0 from the sampled velocities (exact at lags below p);
//             level l >= 1 from block velocities, the displacement between consecutive level-l
//             values over their time apart m^l dt_s: the time average of v over the block (for a
//             displacement integrated from the sampled v, exactly the mean of the block's samples,
//             the block average of Ramirez et al. 2010). A level's block lags are p/m .. p-2.
#include <string>
#include <vector>

#include "analysis/LagSums.hpp"
#include "analysis/ParticleCorrelator.hpp"

namespace repose {

template <class Space>
class DisplacementCorrelator {
 public:
  using Signal = typename ParticleCorrelator<Space>::Signal;

  // spec.average is ignored: the displacements must be decimated for their differences to be
  // block displacements.
  DisplacementCorrelator(MultipleTauSpec spec, int items, int components, double dt_sample)
      : msd_(decimated(spec), CorrelationKind::SquareDifference, items, components),
        velocity_(first_level(spec), CorrelationKind::Product, items, components),
        blocks_(components, msd_.schedule().slots()), dt_sample_(dt_sample) {}

  const MultipleTauSchedule& schedule() const { return msd_.schedule(); }
  std::size_t bytes_per_item() const { return msd_.bytes_per_item() + velocity_.bytes_per_item(); }

  void push(const Signal& displacement, const Signal& velocity) {
    const auto tasks = block_tasks(msd_.schedule().tasks(msd_.schedule().levels_fed()));
    msd_.push(displacement);
    velocity_.push(velocity);
    const auto out = msd_.reduce(tasks, CorrelationKind::DifferenceProduct);
    const int comps = msd_.components();
    for (std::size_t t = 0; t < tasks.size(); ++t)
      blocks_.add(slot(tasks[t]), [&](int c) { return out[t * comps + c]; });
  }

  std::vector<long> msd_lags() const { return msd_.lags(); }
  std::vector<double> msd(int c) const { return msd_.values(c); }
  std::vector<double> msd_origins() const { return msd_.origins(); }

  // C(t): the level-0 lags of the sampled velocities, then the block lags of levels >= 1.
  std::vector<long> vacf_lags() const {
    auto out = velocity_.lags();
    for_blocks([&](int l, int j, int) { out.push_back(msd_.schedule().lag(l, j)); });
    return out;
  }
  std::vector<double> vacf(int c) const {
    auto out = velocity_.values(c);
    for_blocks([&](int l, int, int s) {
      const double duration = msd_.schedule().stride(l) * dt_sample_;
      out.push_back(blocks_.mean(c, s, msd_.items()) / (duration * duration));
    });
    return out;
  }
  std::vector<double> vacf_origins() const {
    auto out = velocity_.origins();
    for_blocks([&](int, int, int s) { out.push_back(double(blocks_.count(s))); });
    return out;
  }

  void save(Hdf5File& out, const std::string& g) const {
    msd_.save(out, g + "/msd");
    velocity_.save(out, g + "/velocity");
    blocks_.save(out, g + "/blocks");
  }
  void load(const Hdf5Reader& in, const std::string& g) {
    msd_.load(in, g + "/msd");
    velocity_.load(in, g + "/velocity");
    blocks_.load(in, g + "/blocks");
  }

 private:
  static MultipleTauSpec decimated(MultipleTauSpec s) { s.average = false; return s; }
  static MultipleTauSpec first_level(MultipleTauSpec s) { s.levels = 1; s.average = false; return s; }

  int slot(const LagTask& t) const { return t.level * msd_.schedule().spec().points + t.slot; }

  // The lags of levels >= 1 whose two blocks are both in the ring: the value before `then`
  // exists (at least slot + 2 values received) and was not overwritten (slot <= p - 2).
  std::vector<LagTask> block_tasks(const std::vector<LagTask>& tasks) const {
    std::vector<LagTask> out;
    for (const auto& t : tasks)
      if (t.level >= 1 && t.slot <= msd_.schedule().spec().points - 2 && msd_.schedule().count_after(t.level) >= t.slot + 2)
        out.push_back(t);
    return out;
  }
  template <class F>
  void for_blocks(F f) const {
    const int p = msd_.schedule().spec().points;
    for (int l = 1; l < msd_.schedule().spec().levels; ++l)
      for (int j = msd_.schedule().first_slot(l); j <= p - 2; ++j)
        if (blocks_.count(l * p + j) > 0) f(l, j, l * p + j);
  }

  ParticleCorrelator<Space> msd_;       // decimated displacements, every level
  ParticleCorrelator<Space> velocity_;  // sampled velocities, level 0 only
  LagSums blocks_;                      // block-velocity products per (level, slot)
  double dt_sample_;
};

}  // namespace repose
