#include "analysis/AngleSweep.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "analysis/RelaxationFit.hpp"
#include "analysis/TiltRamp.hpp"
#include "core/AtomicFile.hpp"
#include "core/BuildInfo.hpp"
#include "core/Checkpoint.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"
#include "core/OutputPaths.hpp"
#include "core/Pipeline.hpp"
#include "core/Simulation.hpp"
#include "core/NumberText.hpp"
#include "core/StopSignal.hpp"
#include "parallel/MpiWorld.hpp"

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

// The log's account of a stage's relaxation fit (analysis/RelaxationFit.hpp).
std::string describe(const RelaxationFit& f) {
  std::ostringstream o;
  if (!std::isfinite(f.gap)) return "relaxation fit: needs 4 windows";
  o << "relaxation fit: steady " << std::scientific << std::setprecision(3) << f.steady << std::fixed;
  if (f.steady > 0) o << ", last window " << std::showpos << std::setprecision(1) << 100 * f.gap / f.steady << std::noshowpos << "%";
  o << ", over " << std::setprecision(1) << f.windows << " windows";
  return o.str();
}

struct Stage {
  double theta = 0;  // a ramp's: where it began
  Outcome outcome = Outcome::WindowLimit;
  double ke_mean = 0, ke_last = 0;  // of the last window, per flowing particle
  // A ramp that started (a raise) or stopped (a lowering) the flow: the angles of the thermo rows
  // either side of the moment KE/N last crossed ke_start (ke_stop), and the ramp's angle at the
  // stage's end (taken at once into the protocol's brackets, so not checkpointed).
  double cross_lo = 0, cross_hi = 0, theta_last = 0;
};

bool tilting(const SweepSpec& s) { return s.tilt_rate > 0; }
bool lowering_ramp(const SweepSpec& s) { return s.lower_rate > 0; }

// The windows a ramp at `rate` needs from theta0 to theta1.
int ramp_windows(const RunConfig& c, double theta0, double theta1, double rate) {
  const double per_window = rate * c.setup.dt * double(c.sweep.window);
  return std::max(1, int(std::ceil(std::fabs(theta1 - theta0) / per_window - 1e-9)));
}

// The most windows any stage of the sweep can have.
int most_windows(const RunConfig& c) {
  const SweepSpec& s = c.sweep;
  int most = s.max_windows;
  if (tilting(s)) most = std::max(most, ramp_windows(c, std::min(s.raise_from, s.theta_end), s.raise_max, s.tilt_rate));
  if (lowering_ramp(s)) most = std::max(most, ramp_windows(c, s.theta_start, s.theta_end, s.lower_rate));
  return most;
}

// The file that holds stage k's group until the sweep assembles its output (written atomically
// when the stage ends: a stage file that exists is complete).
std::string stage_file(const RunConfig& c, int k) { return c.output + ".stage_" + std::to_string(k) + ".h5"; }
std::string stage_group(int k) { return "/sweep/stage_" + std::to_string(k); }
// Window w's cumulative analysis of stage k until the stage's file takes it (written atomically
// after the window, so that a sweep killed mid-stage resumes at its last window).
std::string window_file(const RunConfig& c, int k, int w) {
  return c.output + ".stage_" + std::to_string(k) + ".w_" + std::to_string(w) + ".h5";
}
std::string window_group(int k, int w) { return stage_group(k) + "/windows/w_" + std::to_string(w); }
// vx: the flowing spheres' mean downslope velocity, so that the flux and the momentum balance of
// a ramp can be read from its rows.
const char* const thermo_fields[] = {"step", "time", "ke_trans", "ke_rot", "z_all", "vx"};
constexpr int thermo_width = 6;

// Where a stage stands after its last completed window: what a resumed sweep continues it from
// (with the engine's and the observers' states of that moment, kept beside it in the checkpoint).
struct StagePartial {
  int windows = 0;               // windows done (0: the stage has not begun)
  std::vector<double> means;     // their mean KE/N
  std::vector<double> thermo;    // the stage's thermo rows so far, thermo_width values each
  double ke_last = 0;
};

// Under mpirun every rank runs the same protocol on its part of the scene (the thermo and the
// analysis agree on every rank, so every rank takes the same decisions); rank 0 alone logs and
// writes the files, from states and results every rank holds.
bool root() { return mpi_world().rank == 0; }

// After a signal (StopSignal.hpp) on any rank: stops the sweep where its last checkpoint leaves it.
void stop_if_asked(const RunConfig& c, const std::string& where) {
  const int sig = agreed_stop_signal();
  if (sig == 0) return;
  throw StopRequested(sig, "stopped by " + signal_name(sig) + " " + where + ": " + c.checkpoint +
                               " holds the sweep after its last completed window; `repose sweep " + c.source +
                               " --resume` continues from there, bit for bit");
}

// Runs stages on a pipeline, stage k into stage_group(k) of stage_file(k).
class StageRunner {
 public:
  // Called after every window that does not end its stage, to checkpoint the stage there.
  using WindowDone = std::function<void(const StagePartial&, const Engine&, AnalysisStage&)>;

  StageRunner(const RunConfig& c, std::ostream& log) : c_(c), s_(c.sweep), log_(log) {}

  // raising: theta goes up from a pile at rest (stops when the flow starts, or stays at rest).
  // resumed.windows > 0: the stage goes on after that window, the engine at that moment's state
  // and the observers' states read from the checkpoint.
  // rate != 0: the stage is one ramp from theta at `rate` deg per unit time, to raise_max (a
  // raise, sweep.tilt_rate) or to theta_end (a lowering, sweep.lower_rate, rate < 0).
  Stage run(Pipeline& pipe, double theta, bool raising, double rate, int k, const StagePartial& resumed, const WindowDone& done) {
    Engine& engine = *pipe.engine;
    engine.set_gravity(Gravity{c_.setup.gravity.g, theta});
    auto analysis = pipe.new_analysis(engine);
    StagePartial part = resumed;
    if (part.windows > 0) analysis->load(Hdf5Reader(c_.checkpoint));
    Stage st;
    st.theta = theta;
    st.ke_last = part.ke_last;
    // Windows are all s_.window steps long, so a resumed tilt knows the step it began at.
    const double end = raising ? s_.raise_max : s_.theta_end;
    ramp_ = std::nullopt;
    if (rate != 0) {
      ramp_ = TiltRamp{theta, rate, c_.setup.dt, engine.step() - part.windows * s_.window, s_.tilt_every};
      (raising ? ramp_->hi : ramp_->lo) = end;
    }
    const int windows = ramp_ ? ramp_windows(c_, theta, end, std::fabs(rate)) : s_.max_windows;
    int w = part.windows;
    for (; w < windows; ++w) {
      window(engine, *analysis, part, st);
      part.means.push_back(st.ke_mean);
      if (root())
        write_atomically(window_file(c_, k, w), [&](const std::string& tmp) {
          Hdf5File out(tmp);
          // The group exists with the window's KE/N even where the analysis writes nothing
          // (analysis.enabled = false), so that the stage can copy it.
          out.group(window_group(k, w));
          out.attribute(window_group(k, w), "ke_mean", st.ke_mean);
          out.attribute(window_group(k, w), "ke_last", st.ke_last);
          out.set_prefix(window_group(k, w));
          analysis->write(out);
          out.close();
        });
      st.outcome = ramp_ ? ramp_outcome(w + 1 == windows, raising, st.ke_last) : outcome(part.means, w, raising, st.ke_last);
      const bool goes_on = st.outcome == Outcome::WindowLimit && w + 1 < windows;
      if (goes_on) {
        part.windows = w + 1;
        part.ke_last = st.ke_last;
        done(part, engine, *analysis);
      }
      // Logged after the checkpoint: a window in the log is a window a resume will not repeat.
      log_ << "  theta " << std::fixed << std::setprecision(3) << (ramp_ ? ramp_->theta_at(engine.step()) : theta) << "  window " << w << std::scientific
           << std::setprecision(3) << "  KE/N mean " << st.ke_mean << "  last " << st.ke_last;
      if (s_.relaxation_test && !raising) log_ << "  " << describe(fit_relaxation(part.means));
      log_ << "\n" << std::flush;
      if (!goes_on) break;
      stop_if_asked(c_, "after window " + std::to_string(w) + " of stage " + std::to_string(k));
    }
    if (ramp_) st.theta_last = ramp_->theta_at(engine.step());
    if (ramp_ && st.outcome == (raising ? Outcome::Started : Outcome::Stopped)) find_crossing(part, raising, st);
    write_stage(k, std::min(w + 1, windows), part, *analysis, st);
    log_ << "stage " << stage_group(k) << ": theta " << std::fixed << std::setprecision(3) << theta << " " << name(st.outcome) << "\n";
    return st;
  }

 private:
  // The stage's outcome after window w (WindowLimit: it goes on, unless that was the last).
  Outcome outcome(const std::vector<double>& means, int w, bool raising, double ke_last) const {
    const bool enough = w + 1 >= s_.min_windows;
    if (!raising && ke_last < s_.ke_stop) return Outcome::Stopped;
    if (raising && ke_last > s_.ke_start) return Outcome::Started;
    if (raising && enough && ke_last < s_.ke_stop) return Outcome::Stopped;
    const auto steady = s_.relaxation_test ? kinetic_energy_relaxed : kinetic_energy_steady;
    if (!raising && !s_.hold && enough && steady(means, s_.min_windows, s_.steady_tolerance)) return Outcome::Steady;
    return Outcome::WindowLimit;
  }

  // A ramp's outcome after a window. A raise: started, or at the last window (raise_max) at rest
  // or still slipping. A lowering: stopped, or at the last window (theta_end) still flowing.
  Outcome ramp_outcome(bool last, bool raising, double ke_last) const {
    if (raising && ke_last > s_.ke_start) return Outcome::Started;
    if (!raising && ke_last < s_.ke_stop) return Outcome::Stopped;
    if (!last) return Outcome::WindowLimit;
    return ke_last < s_.ke_stop ? Outcome::Stopped : Outcome::WindowLimit;
  }

  // The ramp's angles at the thermo rows either side of the moment KE/N last crossed to the side
  // the stage ended on: above ke_start (a raise that started), below ke_stop (a lowering that stopped).
  void find_crossing(const StagePartial& part, bool raising, Stage& st) const {
    const auto ended_side = [&](double ke) { return raising ? ke > s_.ke_start : ke < s_.ke_stop; };
    std::size_t r = part.thermo.size() - thermo_width;
    while (r >= thermo_width && ended_side(part.thermo[r - thermo_width + 2])) r -= thermo_width;
    const double at = ramp_->theta_at(long(part.thermo[r]));
    const double before = r >= thermo_width ? ramp_->theta_at(long(part.thermo[r - thermo_width])) : ramp_->theta0;
    st.cross_lo = std::min(at, before);
    st.cross_hi = std::max(at, before);
  }

  // The stage's file, atomically: its thermo rows, its windows' files, its cumulative analysis.
  void write_stage(int k, int windows, const StagePartial& part, AnalysisStage& analysis, const Stage& st) const {
    if (!root()) return;
    const std::string group = stage_group(k);
    write_atomically(stage_file(c_, k), [&](const std::string& tmp) {
      Hdf5File out(tmp);
      for (std::size_t r = 0; r < part.thermo.size(); r += thermo_width)
        for (int f = 0; f < thermo_width; ++f) out.append(group + "/thermo/" + thermo_fields[f], part.thermo[r + f]);
      for (int w = 0; w < windows; ++w) out.copy_from(window_file(c_, k, w), window_group(k, w));
      if (ramp_)
        for (std::size_t r = 0; r < part.thermo.size(); r += thermo_width)
          out.append(group + "/thermo/theta", ramp_->theta_at(long(part.thermo[r])));
      out.set_prefix(group);
      analysis.write(out);
      out.attribute("/", "theta", st.theta);
      if (ramp_) {
        out.attribute("/", "tilt_rate", ramp_->rate);  // negative: a lowering
        out.attribute("/", "tilt_every", double(s_.tilt_every));
      }
      out.attribute("/", "outcome", std::string(name(st.outcome)));
      out.set_prefix("");
      out.close();
    });
  }

  void window(Engine& engine, AnalysisStage& analysis, StagePartial& part, Stage& st) {
    const long end = engine.step() + s_.window;
    double sum = 0;
    int rows = 0;
    while (engine.step() < end) {
      const long step = engine.step();
      const long next_line = std::min(end, (step / c_.thermo_every + 1) * c_.thermo_every);
      const long next_sample = analysis.next_sample(step);
      const long target = std::min(next_line, next_sample);
      const bool sampling = target == next_sample;
      if (ramp_) run_tilting(engine, *ramp_, c_.setup.gravity.g, target - step, sampling);
      else engine.run(target - step, sampling);
      if (sampling) analysis.sample(engine);
      if (target != next_line) continue;
      const Thermo t = engine.thermo();
      const double n = std::max(1, t.n_flowing);
      double row[thermo_width] = {double(t.step), t.time, t.ke_trans / n, t.ke_rot / n, t.z_all, t.vx};
      // Rank 0's numbers on every rank, so that no reduction rounding can part their decisions.
      if (mpi_world().size > 1) MPI_Bcast(row, thermo_width, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      const double ke = row[2];
      part.thermo.insert(part.thermo.end(), row, row + thermo_width);
      sum += ke;
      ++rows;
      st.ke_last = ke;
      if (engine.step() < end) stop_if_asked(c_, "within a window (its steps so far are dropped)");
    }
    st.ke_mean = rows ? sum / rows : st.ke_last;
  }

  const RunConfig& c_;
  const SweepSpec& s_;
  std::ostream& log_;
  std::optional<TiltRamp> ramp_;  // the stage under way is a continuous tilt
};

// The angles of the lowering part: step, then fine_step below fine_below, down to theta_end
// (which is always one of them); below it, the loop ends.
double next_angle(double theta, const SweepSpec& s) {
  const double coarse = theta - s.step;
  const double next = coarse < s.fine_below ? theta - s.fine_step : coarse;
  return theta > s.theta_end + 1e-9 ? std::max(next, s.theta_end) : next;
}

// Where the protocol stands after a stage: what a resumed sweep continues from.
struct Progress {
  enum Phase { Lowering, Bisecting, Raising, Done };
  int phase = Lowering;
  double theta = 0;         // the next stage's angle
  int bisection = 0;        // trials done
  double flowing_theta = 0; // the last angle that flowed while lowering
  double at_rest = 0;       // raising: the last angle at which the flow did not start
  double rest_theta = 0;    // the angle at which `rest` stopped
  SweepResult result;
  std::vector<Stage> stages;
  // The continuing pipeline's state (mid-stage: the running stage's, at its last window); the
  // bracket's flowing top; the pile at rest at the highest angle it stopped (theta_r_lo, then each
  // raise stage that stopped): a raise carries into a new checkout from there (sweep.raise_from).
  EngineState current, flowing, rest;
  StagePartial stage;  // the stage under way (windows = 0 between stages)
};

// analysis: the running stage's observers, saved with a mid-stage checkpoint.
void save(const RunConfig& c, const Scene& scene, const Progress& p, AnalysisStage* analysis = nullptr) {
  if (analysis) analysis->collect();  // collective: before the other ranks leave
  if (!root()) return;
  Checkpoint ck;
  ck.state = p.current;
  keep_geometry(ck, scene);
  ck.config = c.text;
  write_checkpoint(c.checkpoint, ck, [&](Hdf5File& out) {
    const SweepResult& r = p.result;
    out.write("/sweep_progress/numbers", std::vector<double>{double(p.phase), p.theta, double(p.bisection), p.flowing_theta,
                                                             p.at_rest, r.theta_r_lo, r.theta_r_hi, r.theta_m_lo, r.theta_m_hi,
                                                             p.rest_theta}, {10});
    std::vector<double> stages;
    for (const Stage& st : p.stages) stages.insert(stages.end(), {st.theta, double(int(st.outcome)), st.ke_mean, st.ke_last});
    out.write("/sweep_progress/stages", stages, {hsize_t(p.stages.size()), 4});
    if (p.flowing.particles.n > 0) write_engine_state(out, "/sweep_progress/flowing", p.flowing);
    if (p.rest.particles.n > 0) write_engine_state(out, "/sweep_progress/rest", p.rest);
    if (p.stage.windows == 0) return;
    const StagePartial& st = p.stage;
    out.write("/sweep_progress/stage/numbers", std::vector<double>{double(st.windows), st.ke_last}, {2});
    out.write("/sweep_progress/stage/means", st.means, {st.means.size()});
    out.write("/sweep_progress/stage/thermo", st.thermo, {st.thermo.size() / thermo_width, hsize_t(thermo_width)});
    analysis->save(out);
  });
}

// A checkpoint from before the column vx has 5 values a row: vx was not recorded (NaN).
std::vector<double> stage_thermo(const Hdf5Reader& in, const std::string& dataset) {
  std::vector<double> rows = in.doubles(dataset);
  const std::vector<hsize_t> shape = in.shape(dataset);
  if (shape.size() != 2 || shape[1] != thermo_width - 1) return rows;
  std::vector<double> padded;
  for (std::size_t r = 0; r < rows.size(); r += thermo_width - 1) {
    padded.insert(padded.end(), rows.begin() + r, rows.begin() + r + thermo_width - 1);
    padded.push_back(std::numeric_limits<double>::quiet_NaN());
  }
  return padded;
}

Progress load(const RunConfig& c) {
  if (!std::ifstream(c.checkpoint))
    throw ConfigError(c.source + ": no sweep checkpoint " + c.checkpoint + " yet (key 'output.checkpoint'); start the sweep without --resume");
  const Checkpoint ck = read_checkpoint(c.checkpoint);
  if (ck.config != c.text)
    throw ConfigError(c.source + ": the configuration differs from the one that wrote " + c.checkpoint + " (a sweep resumes only unchanged)");
  const Hdf5Reader in(c.checkpoint);
  if (!in.has("/sweep_progress/numbers")) throw ConfigError(c.checkpoint + ": not a sweep's checkpoint (it was written by `repose run`)");
  const auto n = in.doubles("/sweep_progress/numbers");
  const auto st = in.doubles("/sweep_progress/stages");
  if ((n.size() != 9 && n.size() != 10) || st.size() % 4 != 0) throw std::runtime_error(c.checkpoint + ": /sweep_progress has the wrong shape");
  Progress p;
  p.phase = int(n[0]); p.theta = n[1]; p.bisection = int(n[2]); p.flowing_theta = n[3]; p.at_rest = n[4];
  p.result = SweepResult{n[5], n[6], n[7], n[8], 0};
  p.rest_theta = n.size() == 10 ? n[9] : n[5];  // checkpoints before rest_theta kept the rest at theta_r_lo
  for (std::size_t k = 0; k < st.size(); k += 4) p.stages.push_back(Stage{st[k], Outcome(int(st[k + 1])), st[k + 2], st[k + 3]});
  p.current = ck.state;
  if (in.has("/sweep_progress/flowing/gid")) p.flowing = read_engine_state(in, "/sweep_progress/flowing");
  if (in.has("/sweep_progress/rest/gid")) p.rest = read_engine_state(in, "/sweep_progress/rest");
  if (in.has("/sweep_progress/stage/numbers")) {
    const auto sn = in.doubles("/sweep_progress/stage/numbers");
    if (sn.size() != 2) throw std::runtime_error(c.checkpoint + ": /sweep_progress/stage has the wrong shape");
    p.stage.windows = int(sn[0]);
    p.stage.ke_last = sn[1];
    p.stage.means = in.doubles("/sweep_progress/stage/means");
    p.stage.thermo = stage_thermo(in, "/sweep_progress/stage/thermo");
    if (p.stage.windows < 1 || p.stage.means.size() != std::size_t(p.stage.windows) || p.stage.thermo.size() % thermo_width != 0)
      throw std::runtime_error(c.checkpoint + ": /sweep_progress/stage is inconsistent (windows, means and thermo rows disagree)");
  }
  return p;
}

// Runs the protocol's next stage and moves p on; `pipe` is the continuing pipeline (lowering, or
// the pile being raised), made anew from a state when a phase starts.
void next_stage(const RunConfig& c, const Scene& scene, const EngineSetup& setup, StageRunner& runner,
                std::unique_ptr<Pipeline>& pipe, Progress& p, std::ostream& log) {
  const SweepSpec& s = c.sweep;
  SweepResult& r = p.result;
  const int k = int(p.stages.size());
  const StagePartial resumed = p.stage;
  const auto checkpoint = [&](const StagePartial& part, const Engine& engine, AnalysisStage& analysis) {
    p.stage = part;
    p.current = engine.state();
    save(c, scene, p, &analysis);
  };
  p.stage = StagePartial{};
  auto start_raising = [&] {
    p.phase = Progress::Raising;
    p.at_rest = p.rest_theta;  // theta_r_lo, or below it where a lowering ramp ended
    p.theta = tilting(s) ? p.at_rest : p.at_rest + s.raise_step;
    pipe = std::make_unique<Pipeline>(make_pipeline(c, setup, p.rest, log));
    if (p.theta > s.raise_max + 1e-9 || (tilting(s) && p.theta >= s.raise_max)) p.phase = Progress::Done;
  };
  if (p.phase == Progress::Lowering && lowering_ramp(s)) {
    const Stage st = runner.run(*pipe, p.theta, false, -s.lower_rate, k, resumed, checkpoint);
    p.stages.push_back(st);
    if (st.outcome == Outcome::Stopped) {
      r.theta_r_lo = st.cross_lo;
      r.theta_r_hi = st.cross_hi;
      p.rest = pipe->engine->state();
      p.rest_theta = st.theta_last;
      log << "lowering: the flow stopped between " << st.cross_lo << " and " << st.cross_hi << " deg, "
          << (p.theta - st.cross_lo) / s.lower_rate << " time units after the lowering began at " << p.theta
          << " deg; at rest at " << st.theta_last << " deg when the window ended\n";
      start_raising();
    } else {
      log << "the flow did not stop above theta_end = " << s.theta_end << ": no theta_r\n";
      p.phase = Progress::Done;
    }
  } else if (p.phase == Progress::Lowering) {
    const Stage st = runner.run(*pipe, p.theta, false, 0, k, resumed, checkpoint);
    p.stages.push_back(st);
    if (s.hold) {
      if (st.outcome != Outcome::Stopped) p.flowing = pipe->engine->state();
      p.flowing_theta = p.theta;
      log << "hold: done at " << p.theta << " deg (" << name(st.outcome) << ")\n";
      p.phase = Progress::Done;
    } else if (st.outcome == Outcome::Stopped) {
      r.theta_r_lo = p.theta;
      r.theta_r_hi = p.flowing_theta;
      p.rest = pipe->engine->state();
      p.rest_theta = p.theta;
      if (s.bisections > 0 && r.theta_r_hi > r.theta_r_lo) p.phase = Progress::Bisecting; else start_raising();
    } else {
      p.flowing = pipe->engine->state();
      p.flowing_theta = p.theta;
      const double next = next_angle(p.theta, s);
      if (next < s.theta_end - 1e-9) {
        log << "the flow did not stop above theta_end = " << s.theta_end << ": no theta_r\n";
        p.phase = Progress::Done;
      }
      p.theta = next;
    }
  } else if (p.phase == Progress::Bisecting) {
    const double mid = 0.5 * (r.theta_r_lo + r.theta_r_hi);
    Pipeline trial = make_pipeline(c, setup, resumed.windows > 0 ? p.current : p.flowing, log);
    const Stage st = runner.run(trial, mid, false, 0, k, resumed, checkpoint);
    p.stages.push_back(st);
    if (st.outcome == Outcome::Stopped) {
      r.theta_r_lo = mid;
      p.rest = trial.engine->state();
      p.rest_theta = mid;
    } else {
      r.theta_r_hi = mid;
      p.flowing = trial.engine->state();
    }
    if (++p.bisection == s.bisections) start_raising();
  } else if (p.phase == Progress::Raising && tilting(s)) {
    const Stage st = runner.run(*pipe, p.theta, true, s.tilt_rate, k, resumed, checkpoint);
    p.stages.push_back(st);
    if (st.outcome == Outcome::Started) {
      r.theta_m_lo = st.cross_lo;
      r.theta_m_hi = st.cross_hi;
      log << "tilt: the flow started between " << st.cross_lo << " and " << st.cross_hi << " deg, "
          << (st.cross_hi - p.theta) / s.tilt_rate << " time units after the tilt began at " << p.theta << " deg\n";
    } else {
      if (st.outcome == Outcome::Stopped) {
        p.rest = pipe->engine->state();
        p.rest_theta = s.raise_max;
      }
      p.at_rest = s.raise_max;
    }
    p.phase = Progress::Done;
  } else if (p.phase == Progress::Raising) {
    const Stage st = runner.run(*pipe, p.theta, true, 0, k, resumed, checkpoint);
    p.stages.push_back(st);
    if (st.outcome == Outcome::Started) {
      r.theta_m_lo = p.at_rest;
      r.theta_m_hi = p.theta;
      p.phase = Progress::Done;
    } else {
      if (st.outcome == Outcome::Stopped) {  // not a creep at the window limit
        p.rest = pipe->engine->state();
        p.rest_theta = p.theta;
      }
      p.at_rest = p.theta;
      p.theta += s.raise_step;
      if (p.theta > s.raise_max + 1e-9) p.phase = Progress::Done;
    }
  }
  p.stage = StagePartial{};
  p.current = pipe ? pipe->engine->state() : EngineState{};
}

// A completed stage's window files, once the checkpoint no longer needs them.
void remove_window_files(const RunConfig& c, int k) {
  if (!root()) return;
  for (int w = 0; w < most_windows(c); ++w) std::remove(window_file(c, k, w).c_str());
}

// The sweep's output at `path` from the completed stages' files and the summary, atomically.
void write_output(const RunConfig& c, const Progress& p, const std::string& path) {
  write_atomically(path, [&](const std::string& tmp) {
    Hdf5File out(tmp);
    out.attribute("/", "repose_version", build_info().version);
    out.attribute("/", "git_hash", build_info().git_hash);
    out.attribute("/", "config", c.text);
    out.attribute("/", "units", "reduced: d = m = g = 1");
    for (std::size_t k = 0; k < p.stages.size(); ++k) out.copy_from(stage_file(c, int(k)), stage_group(int(k)));
    std::vector<double> theta, outcome, ke;
    for (const Stage& st : p.stages) {
      theta.push_back(st.theta);
      outcome.push_back(double(int(st.outcome)));
      ke.push_back(st.ke_mean);
    }
    const hsize_t n = theta.size();
    const SweepResult& r = p.result;
    out.write("/sweep/theta", theta, {n});
    out.write("/sweep/outcome", outcome, {n});  // 0 steady, 1 stopped, 2 started, 3 window limit
    out.write("/sweep/ke_mean", ke, {n});
    out.attribute("/sweep", "theta_r_lo", r.theta_r_lo);
    out.attribute("/sweep", "theta_r_hi", r.theta_r_hi);
    out.attribute("/sweep", "theta_m_lo", r.theta_m_lo);
    out.attribute("/sweep", "theta_m_hi", r.theta_m_hi);
    out.attribute("/sweep", "ke_stop", c.sweep.ke_stop);
    out.attribute("/sweep", "ke_start", c.sweep.ke_start);
    out.close();
  });
}

// The output, then the stage files go.
void assemble(const RunConfig& c, Progress& p) {
  p.result.stages = int(p.stages.size());
  if (!root()) return;
  write_output(c, p, c.output);
  for (std::size_t k = 0; k < p.stages.size(); ++k) std::remove(stage_file(c, int(k)).c_str());
}

RunConfig first_stage(const RunConfig& c) {
  RunConfig first = c;  // the sweep sets theta itself: the log's gravity line shows its start
  const SweepSpec& s = c.sweep;
  first.setup.gravity.theta_deg = !s.raise_only ? s.theta_start : tilting(s) ? s.raise_from : s.raise_from + s.raise_step;
  return first;
}

// raise_from: the scene must be a pile at rest, or the first raise stage would call a flow
// that never stopped "started" and report a theta_m that is not one.
void require_at_rest(const RunConfig& c, const Scene& scene) {
  const HostParticles& h = scene.particles;
  double ke = 0;
  int flowing = 0;
  for (int i = 0; i < h.n; ++i) {
    if (h.flag(i) != Flowing) continue;
    ++flowing;
    ke += 0.5 * h.mass(i) * (h.v(i, 0) * h.v(i, 0) + h.v(i, 1) * h.v(i, 1) + h.v(i, 2) * h.v(i, 2));
  }
  const double per = flowing ? ke / flowing : 0;
  if (per > c.sweep.ke_stop)
    throw ConfigError(c.source + ": key 'sweep.raise_from' needs a scene at rest, and this one has KE/N = " + number_text(per) +
                      " above sweep.ke_stop = " + number_text(c.sweep.ke_stop) +
                      " (start from the state of a pile that stopped, e.g. a sweep's checkpoint between raise stages)");
}

std::string raise_text(const RunConfig& c) {
  const SweepSpec& s = c.sweep;
  if (!tilting(s)) return "raising in steps of " + number_text(s.raise_step);
  return "a continuous tilt at " + number_text(s.tilt_rate) + " deg per unit time (sweep.tilt_rate), the gravity updated every " +
         std::to_string(s.tilt_every) + " steps (a staircase of " + number_text(s.tilt_rate * c.setup.dt * double(s.tilt_every)) + " deg)";
}

std::string describe_sweep(const RunConfig& c) {
  const SweepSpec& s = c.sweep;
  std::ostringstream log;
  if (s.hold) {
    log << "sweep: a hold (sweep.hold): one stage at theta = " << s.theta_start << " deg of " << s.max_windows << " windows of "
        << s.window << " steps, never judged steady, ended early only if KE/N falls below " << s.ke_stop
        << "; no theta_r, no raising; a checkpoint after every window (" << c.checkpoint << ")\n";
    return log.str();
  }
  const std::string raise = "theta_m by " + raise_text(c) + " up to " + number_text(s.raise_max) + " until KE/N > " +
                            number_text(s.ke_start) + "; a checkpoint after every window (" + c.checkpoint + ")\n";
  if (s.raise_only) {
    log << "sweep: raise only, from the scene at rest at theta = " << s.raise_from
        << " deg (sweep.raise_from; no lowering, no theta_r); windows of " << s.window << " steps";
    if (!tilting(s)) log << " (" << s.min_windows << " to " << s.max_windows << " per stage), at rest below KE/N = " << s.ke_stop;
    log << "; " << raise;
    return log.str();
  }
  if (lowering_ramp(s)) {
    log << "sweep: theta lowered continuously from " << s.theta_start << " towards " << s.theta_end << " deg at " << s.lower_rate
        << " deg per unit time (sweep.lower_rate), the gravity updated every " << s.tilt_every << " steps; windows of " << s.window
        << " steps; stopped when KE/N at a window's end is below " << s.ke_stop
        << "; theta_r bracketed by the thermo rows either side of KE/N's last fall below it (no bisections); " << raise;
    return log.str();
  }
  log << "sweep: theta from " << s.theta_start << " down to " << s.theta_end << " deg in steps of " << s.step
      << (s.fine_below > -90 ? " (" + number_text(s.fine_step) + " below " + number_text(s.fine_below) + ")" : "")
      << "; windows of " << s.window << " steps (" << s.min_windows << " to " << s.max_windows << "), steady within "
      << s.steady_tolerance << (s.relaxation_test ? " and relaxed to within it (exponential fit)" : "") << ", stopped below KE/N = " << s.ke_stop << "; theta_r refined by " << s.bisections
      << " bisections; " << raise;
  return log.str();
}

}  // namespace

bool kinetic_energy_relaxed(const std::vector<double>& m, int span, double tolerance) {
  return kinetic_energy_steady(m, span, tolerance) && fit_relaxation(m).relaxed(tolerance);
}

bool kinetic_energy_steady(const std::vector<double>& m, int span, double tolerance) {
  const int n = int(m.size());
  if (n < std::max(3, span)) return false;
  auto rel = [](double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); };
  return rel(m[n - 1], m[n - 2]) < tolerance && rel(m[n - 2], m[n - 3]) < tolerance &&
         rel(m[n - 1], m[n - std::max(3, span)]) < tolerance;
}

void sweep_status(const RunConfig& c, std::ostream& log, bool preview) {
  if (!root()) return;
  const Progress p = load(c);
  const SweepResult& r = p.result;
  log << std::fixed << std::setprecision(3) << c.checkpoint << ": " << p.stages.size() << " stages done\n";
  for (std::size_t k = 0; k < p.stages.size(); ++k) {
    const Stage& st = p.stages[k];
    log << "  stage " << k << ": theta " << st.theta << "  " << name(st.outcome) << "  KE/N of the last window "
        << std::scientific << std::setprecision(3) << st.ke_mean << std::fixed << "\n";
  }
  const char* phases[] = {"lowering", "bisecting theta_r", "raising to theta_m", "done"};
  log << "now: " << phases[p.phase];
  if (p.phase != Progress::Done) {
    const bool bisecting = p.phase == Progress::Bisecting;
    const double theta = bisecting ? 0.5 * (r.theta_r_lo + r.theta_r_hi) : p.theta;
    log << "; stage " << p.stages.size() << " at theta " << theta;
    if (bisecting) log << " (trial " << p.bisection + 1 << " of " << c.sweep.bisections << ")";
    const bool tilt = p.phase == Progress::Raising && tilting(c.sweep);
    const bool lower = p.phase == Progress::Lowering && lowering_ramp(c.sweep);
    if (tilt) log << " (a continuous tilt)";
    if (lower) log << " (a continuous lowering)";
    const double rate = tilt ? c.sweep.tilt_rate : lower ? -c.sweep.lower_rate : 0;
    if (rate != 0 && p.stage.windows > 0) log << ", now at theta " << theta + rate * c.setup.dt * double(p.stage.windows * c.sweep.window);
    if (p.stage.windows > 0)
      log << " under way: " << p.stage.windows << " windows done, KE/N of the last " << std::scientific << p.stage.means.back()
          << std::fixed << "; " << describe(fit_relaxation(p.stage.means));
    else
      log << " not begun";
  }
  log << "\n";
  if (r.theta_r_hi > 0) log << "theta_r in [" << r.theta_r_lo << ", " << r.theta_r_hi << "] deg\n";
  if (r.theta_m_hi > 0) log << "theta_m in (" << r.theta_m_lo << ", " << r.theta_m_hi << "] deg\n";
  if (p.rest.particles.n > 0)
    log << "pile at rest at theta " << p.rest_theta << " deg: /sweep_progress/rest (a state scene for sweep.raise_from)\n";
  if (!preview || p.stages.empty()) return;
  const std::string path = c.output + ".preview.h5";
  write_output(c, p, path);
  log << "wrote " << path << ": the " << p.stages.size() << " completed stages as the sweep's output would hold them (repose plot " << path << ")\n";
}

void check_sweep(const RunConfig& c, std::ostream& log) {
  if (root()) log << describe_sweep(c);
  check_run(first_stage(c), log);
}

SweepResult run_sweep(const RunConfig& c, std::ostream& log_to, bool resume) {
  const SweepSpec& s = c.sweep;
  std::ostream null_log(nullptr);
  std::ostream& log = root() ? log_to : null_log;
  if (root()) prepare_output_paths(c, true);
  if (mpi_world().size > 1) MPI_Barrier(MPI_COMM_WORLD);  // the directories exist before any rank writes
  log << format(build_info()) << "\n" << describe(first_stage(c)) << "\n" << describe_sweep(c);
  const Scene scene = make_scene(c, log);
  EngineSetup setup = process_setup(c);
  setup.box = scene.box;
  setup.walls = scene.walls(wall_params(c, setup.params));
  StageRunner runner(c, log);
  Progress p;
  std::unique_ptr<Pipeline> pipe;
  if (resume) {
    p = load(c);
    if (p.phase == Progress::Done && std::ifstream(c.output)) {
      log << "the sweep in " << c.checkpoint << " had finished; its output is " << c.output << "\n";
      p.result.stages = int(p.stages.size());
      return p.result;
    }
    for (std::size_t k = 0; k < p.stages.size(); ++k)
      if (!std::ifstream(stage_file(c, int(k))))
        throw std::runtime_error(stage_file(c, int(k)) + ": a completed stage's file is missing; the sweep cannot resume");
    for (int w = 0; w < p.stage.windows; ++w)
      if (!std::ifstream(window_file(c, int(p.stages.size()), w)))
        throw std::runtime_error(window_file(c, int(p.stages.size()), w) + ": a completed window's file is missing; the sweep cannot resume");
    if (p.phase != Progress::Done && p.phase != Progress::Bisecting) pipe = std::make_unique<Pipeline>(make_pipeline(c, setup, p.current, log));
    log << "resumed from " << c.checkpoint << " after " << p.stages.size() << " stages";
    if (p.stage.windows > 0) log << " and " << p.stage.windows << " windows of the next";
    log << "\n";
  } else if (s.raise_only) {
    require_at_rest(c, scene);
    p.phase = Progress::Raising;
    p.at_rest = s.raise_from;
    p.theta = tilting(s) ? s.raise_from : s.raise_from + s.raise_step;
    pipe = std::make_unique<Pipeline>(make_pipeline(c, setup, scene, log));
  } else {
    p.theta = p.flowing_theta = s.theta_start;
    pipe = std::make_unique<Pipeline>(make_pipeline(c, setup, scene, log));
  }
  if (pipe) log << "engine: " << pipe->engine->description() << "\n";
  while (p.phase != Progress::Done) {
    next_stage(c, scene, setup, runner, pipe, p, log);
    save(c, scene, p);
    remove_window_files(c, int(p.stages.size()) - 1);
    if (p.phase != Progress::Done) stop_if_asked(c, "after stage " + std::to_string(p.stages.size() - 1));
  }
  assemble(c, p);
  const SweepResult& result = p.result;
  log << std::fixed << std::setprecision(3);
  if (s.hold) log << "held at " << s.theta_start << " deg";
  else if (s.raise_only) log << "raised from rest at " << s.raise_from << " deg";
  else log << "theta_r in [" << result.theta_r_lo << ", " << result.theta_r_hi << "] deg";
  if (result.theta_m_hi > 0) log << ", theta_m in (" << result.theta_m_lo << ", " << result.theta_m_hi << "] deg";
  else if (s.raise_only) log << ", at rest up to " << p.at_rest << " deg (raise_max " << s.raise_max << ")";
  log << "; wrote " << c.output << "\n";
  return result;
}

}  // namespace repose
