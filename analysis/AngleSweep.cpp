#include "analysis/AngleSweep.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <vector>

#include "core/BuildInfo.hpp"
#include "core/Hdf5File.hpp"
#include "core/Pipeline.hpp"

namespace repose {

namespace {

enum class Outcome { Steady, Stopped, Started, WindowLimit };
const char* name(Outcome o) {
  switch (o) {
    case Outcome::Steady: return "steady";
    case Outcome::Stopped: return "stopped";
    case Outcome::Started: return "started";
    default: return "window limit";
  }
}

struct Stage {
  double theta = 0;
  Outcome outcome = Outcome::WindowLimit;
  double ke_mean = 0, ke_last = 0;  // of the last window, per flowing particle
};

// Runs stages on a pipeline, each into its own group of the output.
class StageRunner {
 public:
  StageRunner(const RunConfig& c, Hdf5File& out, std::ostream& log) : c_(c), s_(c.sweep), out_(out), log_(log) {}

  // raising: theta goes up from a pile at rest (stops when the flow starts, or stays at rest).
  Stage run(Pipeline& pipe, double theta, bool raising) {
    Engine& engine = *pipe.engine;
    engine.set_gravity(Gravity{c_.setup.gravity.g, theta});
    auto analysis = pipe.new_analysis(engine);
    const std::string group = "/sweep/stage_" + std::to_string(count_++);
    std::vector<double> means;
    Stage st;
    st.theta = theta;
    for (int w = 0; w < s_.max_windows; ++w) {
      window(engine, *analysis, group, st);
      means.push_back(st.ke_mean);
      out_.set_prefix(group + "/windows/w_" + std::to_string(w));
      analysis->write(out_);
      out_.set_prefix("");
      log_ << "  theta " << std::fixed << std::setprecision(3) << theta << "  window " << w << std::scientific
           << std::setprecision(3) << "  KE/N mean " << st.ke_mean << "  last " << st.ke_last << "\n" << std::flush;
      const bool enough = w + 1 >= s_.min_windows;
      if (!raising && st.ke_last < s_.ke_stop) { st.outcome = Outcome::Stopped; break; }
      if (raising && st.ke_last > s_.ke_start) { st.outcome = Outcome::Started; break; }
      if (raising && enough && st.ke_last < s_.ke_stop) { st.outcome = Outcome::Stopped; break; }
      if (!raising && enough && steady(means)) { st.outcome = Outcome::Steady; break; }
    }
    out_.set_prefix(group);
    analysis->write(out_);
    out_.attribute("/", "theta", theta);
    out_.attribute("/", "outcome", std::string(name(st.outcome)));
    out_.set_prefix("");
    out_.flush();
    log_ << "stage " << group << ": theta " << std::fixed << std::setprecision(3) << theta << " " << name(st.outcome) << "\n";
    stages_.push_back(st);
    return st;
  }
  const std::vector<Stage>& stages() const { return stages_; }

 private:
  bool steady(const std::vector<double>& m) const {
    const std::size_t n = m.size();
    if (n < 3) return false;
    auto rel = [](double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); };
    return rel(m[n - 1], m[n - 2]) < s_.steady_tolerance && rel(m[n - 2], m[n - 3]) < s_.steady_tolerance;
  }

  void window(Engine& engine, AnalysisStage& analysis, const std::string& group, Stage& st) {
    const long end = engine.step() + s_.window;
    double sum = 0;
    int rows = 0;
    while (engine.step() < end) {
      const long step = engine.step();
      const long next_line = std::min(end, (step / c_.thermo_every + 1) * c_.thermo_every);
      const long next_sample = analysis.next_sample(step);
      const long target = std::min(next_line, next_sample);
      const bool sampling = target == next_sample;
      engine.run(target - step, sampling);
      if (sampling) analysis.sample(engine);
      if (target != next_line) continue;
      const Thermo t = engine.thermo();
      const double n = std::max(1, t.n_flowing), ke = t.ke_trans / n;
      const double row[] = {double(t.step), t.time, ke, t.ke_rot / n, t.z_all};
      const char* fields[] = {"step", "time", "ke_trans", "ke_rot", "z_all"};
      for (int k = 0; k < 5; ++k) out_.append(group + "/thermo/" + fields[k], row[k]);
      sum += ke;
      ++rows;
      st.ke_last = ke;
    }
    st.ke_mean = rows ? sum / rows : st.ke_last;
  }

  const RunConfig& c_;
  const SweepSpec& s_;
  Hdf5File& out_;
  std::ostream& log_;
  int count_ = 0;
  std::vector<Stage> stages_;
};

// The angles of the lowering part: step, then fine_step below fine_below, down to theta_end
// (which is always one of them); below it, the loop ends.
double next_angle(double theta, const SweepSpec& s) {
  const double coarse = theta - s.step;
  const double next = coarse < s.fine_below ? theta - s.fine_step : coarse;
  return theta > s.theta_end + 1e-9 ? std::max(next, s.theta_end) : next;
}

}  // namespace

SweepResult run_sweep(const RunConfig& c, std::ostream& log) {
  const SweepSpec& s = c.sweep;
  log << format(build_info()) << "\n" << describe(c) << "\n"
      << "sweep: theta from " << s.theta_start << " down to " << s.theta_end << " deg in steps of " << s.step
      << (s.fine_below > -90 ? " (" + std::to_string(s.fine_step) + " below " + std::to_string(s.fine_below) + ")" : "")
      << "; windows of " << s.window << " steps (" << s.min_windows << " to " << s.max_windows << "), steady within "
      << s.steady_tolerance << ", stopped below KE/N = " << s.ke_stop << "; theta_r refined by " << s.bisections
      << " bisections; theta_m by raising in steps of " << s.raise_step << " up to " << s.raise_max
      << " until KE/N > " << s.ke_start << "\n";
  const Scene scene = make_scene(c, log);
  EngineSetup setup = c.setup;
  setup.box = scene.box;
  setup.walls = scene.walls(setup.params);

  const std::string tmp = c.output + ".tmp." + std::to_string(::getpid());
  SweepResult result;
  try {
    Hdf5File out(tmp);
    out.attribute("/", "repose_version", build_info().version);
    out.attribute("/", "git_hash", build_info().git_hash);
    out.attribute("/", "config", c.text);
    out.attribute("/", "units", "reduced: d = m = g = 1");
    StageRunner runner(c, out, log);

    Pipeline pipe = make_pipeline(c, setup, scene.particles, log);
    EngineState flowing, rest;
    double flowing_theta = s.theta_start;
    bool stopped = false;
    for (double theta = s.theta_start; theta >= s.theta_end - 1e-9; theta = next_angle(theta, s)) {
      const Stage st = runner.run(pipe, theta, false);
      if (st.outcome == Outcome::Stopped) {
        result.theta_r_lo = theta;
        result.theta_r_hi = flowing_theta;
        rest = pipe.engine->state();
        stopped = true;
        break;
      }
      flowing = pipe.engine->state();
      flowing_theta = theta;
    }
    if (stopped && result.theta_r_hi > result.theta_r_lo) {
      for (int b = 0; b < s.bisections; ++b) {
        const double mid = 0.5 * (result.theta_r_lo + result.theta_r_hi);
        Pipeline trial = make_pipeline(c, setup, flowing, log);
        if (runner.run(trial, mid, false).outcome == Outcome::Stopped) {
          result.theta_r_lo = mid;
          rest = trial.engine->state();
        } else {
          result.theta_r_hi = mid;
          flowing = trial.engine->state();
        }
      }
    }
    if (stopped) {
      Pipeline pile = make_pipeline(c, setup, rest, log);
      double at_rest = result.theta_r_lo;
      for (double theta = at_rest + s.raise_step; theta <= s.raise_max + 1e-9; theta += s.raise_step) {
        if (runner.run(pile, theta, true).outcome == Outcome::Started) {
          result.theta_m_lo = at_rest;
          result.theta_m_hi = theta;
          break;
        }
        at_rest = theta;
      }
    } else {
      log << "the flow did not stop above theta_end = " << s.theta_end << ": no theta_r\n";
    }
    std::vector<double> theta, outcome, ke;
    for (const Stage& st : runner.stages()) {
      theta.push_back(st.theta);
      outcome.push_back(double(int(st.outcome)));
      ke.push_back(st.ke_mean);
    }
    const hsize_t n = theta.size();
    out.write("/sweep/theta", theta, {n});
    out.write("/sweep/outcome", outcome, {n});  // 0 steady, 1 stopped, 2 started, 3 window limit
    out.write("/sweep/ke_mean", ke, {n});
    out.attribute("/sweep", "theta_r_lo", result.theta_r_lo);
    out.attribute("/sweep", "theta_r_hi", result.theta_r_hi);
    out.attribute("/sweep", "theta_m_lo", result.theta_m_lo);
    out.attribute("/sweep", "theta_m_hi", result.theta_m_hi);
    out.attribute("/sweep", "ke_stop", s.ke_stop);
    result.stages = int(n);
    out.close();
  } catch (...) {
    std::rename(tmp.c_str(), (c.output + ".partial").c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), c.output.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + c.output);
  log << std::fixed << std::setprecision(3) << "theta_r in [" << result.theta_r_lo << ", " << result.theta_r_hi << "] deg";
  if (result.theta_m_hi > 0) log << ", theta_m in (" << result.theta_m_lo << ", " << result.theta_m_hi << "] deg";
  log << "; wrote " << c.output << "\n";
  return result;
}

}  // namespace repose
