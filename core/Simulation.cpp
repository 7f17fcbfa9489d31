#include "core/Simulation.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "analysis/Analysis.hpp"
#include "core/BuildInfo.hpp"
#include "core/AtomicFile.hpp"
#include "core/Checkpoint.hpp"
#include "core/OutputPaths.hpp"
#include "core/Pipeline.hpp"
#include "core/ParticleFrames.hpp"
#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "core/Hdf5File.hpp"
#include "core/LammpsData.hpp"
#include "core/NumericalError.hpp"
#include "core/StopSignal.hpp"
#include "parallel/MpiWorld.hpp"

namespace repose {

EngineSetup process_setup(const RunConfig& c) {
  EngineSetup setup = c.setup;
  const auto& grid = setup.parallel.grid;
  if (grid[0] > 0 && grid[0] * grid[1] != mpi_world().size)
    throw ConfigError(c.source + ": keys 'parallel.px' x 'parallel.py' = " + std::to_string(grid[0]) + " x " +
                      std::to_string(grid[1]) + " must equal the number of MPI ranks, " + std::to_string(mpi_world().size));
  if (mpi_world().size > 1) setup.parallel.comm = MPI_COMM_WORLD;
  return setup;
}

namespace {

const char* const thermo_fields[] = {"step", "time", "ke_trans", "ke_rot", "pe_grav", "elastic", "diss_normal",
                                     "diss_tangential", "diss_sliding", "z_flowing", "z_all", "sliding_fraction",
                                     "max_overlap", "hard", "vx", "vy", "vz"};

std::vector<double> thermo_row(const Thermo& t) {
  const double n = std::max(1, t.n_flowing);
  return {double(t.step), t.time, t.ke_trans / n, t.ke_rot / n, t.pe_grav / n, t.elastic / n,
          t.diss_normal / n, t.diss_tangential / n, t.diss_sliding / n, t.z_flowing, t.z_all,
          t.sliding_fraction, t.max_overlap, double(t.hard), t.vx, t.vy, t.vz};
}

// The inverse for the log's ledger baseline (energies per particle: n_flowing = 1).
Thermo thermo_of_row(const std::vector<double>& r) {
  Thermo t;
  t.n_flowing = 1;
  t.step = long(r[0]); t.time = r[1]; t.ke_trans = r[2]; t.ke_rot = r[3]; t.pe_grav = r[4]; t.elastic = r[5];
  t.diss_normal = r[6]; t.diss_tangential = r[7]; t.diss_sliding = r[8];
  return t;
}

void append_thermo(Hdf5File& out, const std::vector<double>& row) {
  // A checkpoint written before the columns "hard" and "vx, vy, vz" existed has shorter rows:
  // soft (0), velocity not recorded (NaN).
  for (std::size_t k = 0; k < std::size(thermo_fields); ++k) {
    const std::string field = thermo_fields[k];
    const double missing = field == "hard" ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    out.append("/thermo/" + field, k < row.size() ? row[k] : missing);
  }
}

// This rank's particles at their rows (global-id order) of /particles/final.
void write_final(Hdf5File& out, const HostParticles& p, const ParticleRows& place) {
  std::vector<int> order;
  std::vector<hsize_t> rows;
  place.place(p, order, rows);
  std::vector<double> x, v, w, r;
  std::vector<std::int64_t> id, flag;
  for (int i : order) {
    for (int d = 0; d < 3; ++d) { x.push_back(p.x(i, d)); v.push_back(p.v(i, d)); w.push_back(p.omega(i, d)); }
    r.push_back(p.radius(i)); id.push_back(p.gid(i)); flag.push_back(p.flag(i));
  }
  const hsize_t n = place.total();
  out.write_rows("/particles/final/position", x, rows, n, 3);
  out.write_rows("/particles/final/velocity", v, rows, n, 3);
  out.write_rows("/particles/final/angular_velocity", w, rows, n, 3);
  out.write_rows("/particles/final/radius", r, rows, n, 0);
  out.write_rows("/particles/final/id", id, rows, n, 0);
  out.write_rows("/particles/final/frozen", flag, rows, n, 0);
}

// One output file for every rank: the same temporary name everywhere (rank 0's pid).
std::string temporary_name(const std::string& output) {
  long pid = ::getpid();
  if (mpi_world().size > 1) MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  return output + ".tmp." + std::to_string(pid);
}

std::string eta(double seconds) {
  std::ostringstream o;
  const long s = long(seconds + 0.5);
  o << s / 3600 << ":" << std::setw(2) << std::setfill('0') << s / 60 % 60 << ":" << std::setw(2) << s % 60;
  return o.str();
}

// A transient status line for terminals, rewritten in place between the log lines.
class Progress {
 public:
  Progress(std::ostream& log, long first, long last)
      : on_(&log == &std::cout && ::isatty(STDOUT_FILENO)), first_(first), last_(last), start_(clock::now()), shown_(start_) {}
  void update(long step, double time, int n_flowing) {
    const auto now = clock::now();
    if (!on_ || std::chrono::duration<double>(now - shown_).count() < 0.5) return;
    shown_ = now;
    const double sec = std::chrono::duration<double>(now - start_).count(), done = double(step - first_);
    std::cout << "\r  step " << step << " / " << last_ << "  t " << std::fixed << std::setprecision(3) << time
              << std::scientific << std::setprecision(2) << "  " << n_flowing * done / std::max(sec, 1e-9)
              << " p-steps/s  ETA " << eta(done > 0 ? sec * (last_ - step) / done : 0) << "   " << std::flush;
  }
  // Called before a log line: the status line is erased first.
  void clear() const {
    if (on_) std::cout << "\r" << std::string(78, ' ') << "\r";
  }

 private:
  using clock = std::chrono::steady_clock;
  bool on_;
  long first_, last_;
  clock::time_point start_, shown_;
};

// t0: the first row, per particle (thermo_of_row).
std::string log_line(const Thermo& t, const Thermo& t0, double rate, bool ledger) {
  const double n = std::max(1, t.n_flowing);
  const double dissipated = (t.diss_normal + t.diss_tangential + t.diss_sliding) / n - (t0.diss_normal + t0.diss_tangential + t0.diss_sliding);
  const double residual = dissipated > 0 ? (t.total() / n - t0.total()) / dissipated : 0.0;
  std::ostringstream o;
  o << "step " << std::setw(9) << t.step << "  t " << std::fixed << std::setprecision(3) << std::setw(9) << t.time
    << std::scientific << std::setprecision(4) << "  KE/N " << t.ke_trans / n << "  rot/N " << t.ke_rot / n
    << std::setprecision(3) << "  vx " << t.vx
    << std::fixed << std::setprecision(3) << "  z " << t.z_flowing << " (" << t.z_all << " with base)"
    << std::scientific << std::setprecision(2) << "  ledger ";
  if (ledger) o << residual; else o << "off";
  o << "  " << rate << " p-steps/s";
  return o.str();
}


// A run continues from its checkpoint only with the same configuration, up to the keys that do
// not change the trajectory (resumable_keys: run length, intervals, backend, file names).
void check_resumable(const RunConfig& c, const Checkpoint& ck) {
  const RunConfig old = parse_config(ck.config, c.checkpoint + " (its stored configuration)");
  if (old.trajectory_text != c.trajectory_text) {
    std::string allowed;
    for (const auto& k : resumable_keys) allowed += (allowed.empty() ? "" : ", ") + k;
    throw ConfigError(c.source + ": the configuration differs from the one that wrote " + c.checkpoint +
                      " (on --resume only these may change: " + allowed + ")");
  }
  if (ck.state.step > c.steps)
    throw ConfigError(c.source + ": key 'run.steps' is " + std::to_string(c.steps) + ", below the checkpoint's step " +
                      std::to_string(ck.state.step));
}

// The pipeline at step 0 from the scene, or at the checkpoint's step from it.
Pipeline start_run(const RunConfig& c, bool resume, Checkpoint& ck, std::ostream& log) {
  EngineSetup setup = process_setup(c);
  if (resume) {
    if (!std::ifstream(c.checkpoint))
      throw ConfigError(c.source + ": --resume, but there is no checkpoint " + c.checkpoint +
                        " (key 'output.checkpoint'); run without --resume to start");
    ck = read_checkpoint(c.checkpoint);
    check_resumable(c, ck);
    setup.box = ck.box;
    setup.walls = geometry_of(ck).walls(wall_params(c, setup.params));
    Pipeline pipe = make_pipeline(c, setup, ck.state, log);
    pipe.analysis->load(Hdf5Reader(c.checkpoint));
    log << "resumed from " << c.checkpoint << " at step " << ck.state.step << "\n";
    return pipe;
  }
  const Scene scene = make_scene(c, log);
  setup.box = scene.box;
  setup.walls = scene.walls(wall_params(c, setup.params));
  keep_geometry(ck, scene);
  ck.config = c.text;
  return make_pipeline(c, setup, scene, log);
}

void write_attributes(Hdf5File& out, const RunConfig& c, const Engine& engine) {
  const BuildInfo b = build_info();
  out.attribute("/", "repose_version", b.version);
  out.attribute("/", "git_hash", b.git_hash);
  out.attribute("/", "kokkos", b.kokkos_version + " " + b.backends);
  out.attribute("/", "execution_space", engine.description());
  out.attribute("/", "mpi", b.mpi_library);
  out.attribute("/", "config", c.text);
  out.attribute("/", "units", c.units == "si" ? "SI: m, kg, s" : "reduced: d = m = g = 1");
  out.attribute("/", "host_threads", double(Kokkos::DefaultHostExecutionSpace().concurrency()));
  out.attribute("/", "mpi_ranks", double(mpi_world().size));
}

// OUTPUT.h5 -> OUTPUT.xdmf (OUTPUT.xdmf beside any other name).
std::string xdmf_path(const std::string& output) {
  const auto dot = output.find_last_of('.'), slash = output.find_last_of('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_ext ? output.substr(0, dot) : output) + ".xdmf";
}

std::string timing_line(const AnalysisStage& analysis, double wall) {
  double total = 0;
  std::ostringstream o;
  o << "analysis time:";
  for (const auto& [name, sec] : analysis.timings()) {
    o << " " << name << " " << std::fixed << std::setprecision(2) << sec << " s;";
    total += sec;
  }
  o << " " << std::setprecision(1) << 100.0 * total / std::max(wall, 1e-9) << "% of the run";
  return o.str();
}

// Everything a run does before its first step, logged: the configuration, the scene (or the
// checkpoint), the engine with its time-step check, the analysis stage.
Pipeline begin_run(const RunConfig& c, bool resume, Checkpoint& ck, std::ostream& log) {
  log << format(build_info()) << "\n" << describe(c) << "\n";
  Pipeline pipe = start_run(c, resume, ck, log);
  log << "engine: " << pipe.engine->description() << ", " << pipe.engine->host_state().n << " particles\n"
      << pipe.analysis->describe() << "\n";
  return pipe;
}

}  // namespace

void check_run(const RunConfig& c, std::ostream& log_to) {
  std::ostream null_log(nullptr);
  std::ostream& log = mpi_world().rank == 0 ? log_to : null_log;
  if (mpi_world().rank == 0) prepare_output_paths(c, false);
  Checkpoint ck;
  begin_run(c, false, ck, log);
  log << "check: " << c.source << ": the configuration is valid; no step taken, nothing written\n";
}

// A signal seen by any rank stops every rank at the same thermo line.
int agreed_stop_signal() {
  int sig = stop_signal();
  if (mpi_world().size > 1) MPI_Allreduce(MPI_IN_PLACE, &sig, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return sig;
}

// Under MPI every rank steps and reduces, and all ranks write the one output file together
// (parallel HDF5: each its own particles' rows); rank 0 logs, and writes the checkpoint from the
// gathered state.
RunSummary run_simulation(const RunConfig& c, std::ostream& log_to, bool resume) {
  const bool root = mpi_world().rank == 0, parallel = mpi_world().size > 1;
  std::ostream null_log(nullptr);
  std::ostream& log = root ? log_to : null_log;
  if (root) prepare_output_paths(c, true);
  if (parallel) MPI_Barrier(MPI_COMM_WORLD);  // the directories exist before any rank opens the file
  Checkpoint ck;
  Pipeline pipe = begin_run(c, resume, ck, log);
  Engine& engine = *pipe.engine;
  AnalysisStage& analysis = *pipe.analysis;
  const HostParticles initial = engine.host_state();
  const int n_particles = initial.n;

  const std::string tmp = temporary_name(c.output);
  RunSummary summary;
  std::string xdmf_text;
  try {
    std::unique_ptr<Hdf5File> file = parallel ? std::make_unique<Hdf5File>(tmp, MPI_COMM_WORLD) : std::make_unique<Hdf5File>(tmp);
    Hdf5File& out = *file;
    write_attributes(out, c, engine);
    if (!resume) ck.thermo.push_back(thermo_row(engine.thermo()));
    for (const auto& row : ck.thermo) append_thermo(out, row);
    ParticleFrames frames(out, ck.box, initial);
    const Thermo t0 = thermo_of_row(ck.thermo.front());
    const auto start = std::chrono::steady_clock::now();
    auto t_line = start;
    const long first = engine.step();
    const int n_flowing = engine.thermo().n_flowing;
    Progress progress(log, first, c.steps);
    const auto save_checkpoint = [&] {
      ck.state = engine.state();
      analysis.collect();
      if (root) write_checkpoint(c.checkpoint, ck, [&](Hdf5File& f) { analysis.save(f); });
    };
    // A run of no steps still leaves its checkpoint: a scene (a LAMMPS data file, another run's
    // state with new settings) converted into a state that `scene.kind = "state"` starts from.
    if (first == c.steps) save_checkpoint();
    long next_sample = analysis.next_sample(first), line_start = first;
    for (long done = first; done < c.steps;) {
      const long next_line = std::min(c.steps, (done / c.thermo_every + 1) * c.thermo_every);
      const long target = std::min(next_line, next_sample);
      const bool sampling = target == next_sample;
      engine.run(target - done, sampling);
      done = target;
      if (sampling) {
        analysis.sample(engine);
        next_sample = analysis.next_sample(done);
      }
      if (root) progress.update(done, done * c.setup.dt, n_flowing);
      if (done != next_line) continue;
      const auto now = std::chrono::steady_clock::now();
      const Thermo t = engine.thermo();
      const double rate = t.n_flowing * double(done - line_start) / std::max(std::chrono::duration<double>(now - t_line).count(), 1e-9);
      t_line = now;
      line_start = done;
      ck.thermo.push_back(thermo_row(t));
      append_thermo(out, ck.thermo.back());
      analysis.write(out);
      out.flush();
      if (root) progress.clear();
      const double elapsed = std::chrono::duration<double>(now - start).count();
      log << log_line(t, t0, rate, c.setup.energy_ledger) << "  ETA " << eta(elapsed * (c.steps - done) / double(done - first)) << "\n" << std::flush;
      summary.last = t;
      if ((c.snapshot_every > 0 && done % c.snapshot_every == 0) || done == c.steps)
        frames.append(out, engine.owned_particles(), done, done * c.setup.dt);
      const int stop = agreed_stop_signal();
      if ((c.checkpoint_every > 0 && done % c.checkpoint_every == 0) || done == c.steps || stop) save_checkpoint();
      if (stop && done != c.steps)
        throw StopRequested(stop, "stopped by " + signal_name(stop) + " at step " + std::to_string(done) + " of " +
                                      std::to_string(c.steps) + ": the checkpoint " + c.checkpoint + " is at that step, " +
                                      c.output + ".partial holds the output so far; `repose run " + c.source +
                                      " --resume` continues bit for bit");
    }
    summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!analysis.timings().empty())
      log << timing_line(analysis, summary.wall_seconds) << "\n" << memory_line(analysis.memory(), mpi_world().size) << "\n";
    summary.particle_steps_per_second = engine.thermo().n_flowing * double(c.steps - first) / std::max(summary.wall_seconds, 1e-9);
    summary.n_particles = n_particles;
    write_final(out, engine.owned_particles(), frames.rows());
    const std::string h5name = c.output.substr(c.output.find_last_of('/') + 1);
    xdmf_text = particle_xdmf(h5name, frames, analysis.xdmf(h5name));
    out.close();
  } catch (...) {
    if (root) std::rename(tmp.c_str(), (c.output + ".partial").c_str());
    throw;
  }
  if (parallel) MPI_Barrier(MPI_COMM_WORLD);  // every rank has closed the file
  if (!root) return summary;
  if (std::rename(tmp.c_str(), c.output.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + c.output);
  std::remove((c.output + ".partial").c_str());  // an interrupted attempt's output, superseded
  write_atomically(xdmf_path(c.output), [&](const std::string& path) {
    std::ofstream x(path);
    x << xdmf_text;
    if (!x) throw std::runtime_error("cannot write " + path);
  });
  log << "wrote " << c.output << " (" << std::fixed << std::setprecision(1) << summary.wall_seconds << " s, "
      << std::scientific << std::setprecision(3) << summary.particle_steps_per_second << " particle-steps/s)\n";
  return summary;
}

}  // namespace repose
