#include "core/Simulation.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <sstream>

#include "analysis/Analysis.hpp"
#include "core/BuildInfo.hpp"
#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "core/Hdf5File.hpp"
#include "core/LammpsData.hpp"
#include "core/NumericalError.hpp"

namespace repose {

namespace {

Scene make_scene(const RunConfig& c, std::ostream& log) {
  if (c.scene_kind == "lammps_data") {
    Scene s = read_lammps_data(c.data_file);
    s.has_floor = !std::isnan(c.floor_z);
    s.floor_z = c.floor_z;
    log << "scene: " << s.particles.n << " spheres (" << s.n_base << " frozen) from " << c.data_file << "\n";
    return s;
  }
  return build_chute(c.chute, [&](const std::string& m) { log << m << "\n"; });
}

// The engine and the analysis stage, both on the execution space the configuration names.
struct Pipeline {
  std::unique_ptr<Engine> engine;
  std::unique_ptr<AnalysisStage> analysis;
};

template <class Space>
Pipeline make_pipeline_on(const RunConfig& c, const EngineSetup& s, const HostParticles& p, std::ostream& log) {
  Pipeline out;
  out.engine = make_engine<Space>(s, p, [&log](const std::string& m) { log << m << "\n"; });
  out.analysis = make_analysis<Space>(c.analysis, *out.engine);
  return out;
}

Pipeline make_pipeline(const RunConfig& c, const EngineSetup& s, const HostParticles& p, std::ostream& log) {
  if (c.backend == "serial") {
#ifdef KOKKOS_ENABLE_SERIAL
    return make_pipeline_on<Kokkos::Serial>(c, s, p, log);
#endif
  } else if (c.backend == "openmp") {
#ifdef KOKKOS_ENABLE_OPENMP
    return make_pipeline_on<Kokkos::OpenMP>(c, s, p, log);
#endif
  } else if (c.backend == "cuda") {
#ifdef KOKKOS_ENABLE_CUDA
    return make_pipeline_on<Kokkos::Cuda>(c, s, p, log);
#endif
  } else {
    return make_pipeline_on<DefaultSpace>(c, s, p, log);
  }
  throw ConfigError(c.source + ": key 'run.backend' is '" + c.backend + "', which this build does not have (" +
                    build_info().backends + ")");
}

const char* const thermo_fields[] = {"step", "time", "ke_trans", "ke_rot", "pe_grav", "elastic", "diss_normal",
                                     "diss_tangential", "diss_sliding", "z_flowing", "z_all", "sliding_fraction",
                                     "max_overlap"};

void append_thermo(Hdf5File& out, const Thermo& t) {
  const double n = std::max(1, t.n_flowing);
  const double values[] = {double(t.step), t.time, t.ke_trans / n, t.ke_rot / n, t.pe_grav / n, t.elastic / n,
                           t.diss_normal / n, t.diss_tangential / n, t.diss_sliding / n, t.z_flowing, t.z_all,
                           t.sliding_fraction, t.max_overlap};
  for (std::size_t k = 0; k < std::size(thermo_fields); ++k) out.append(std::string("/thermo/") + thermo_fields[k], values[k]);
}

void write_final(Hdf5File& out, const HostParticles& p) {
  const hsize_t n = hsize_t(p.n);
  std::vector<double> x(3 * n), v(3 * n), w(3 * n), r(n);
  std::vector<std::int64_t> id(n), flag(n);
  for (int i = 0; i < p.n; ++i) {
    for (int d = 0; d < 3; ++d) { x[3 * i + d] = p.x(i, d); v[3 * i + d] = p.v(i, d); w[3 * i + d] = p.omega(i, d); }
    r[i] = p.radius(i); id[i] = p.gid(i); flag[i] = p.flag(i);
  }
  out.write("/particles/final/position", x, {n, 3});
  out.write("/particles/final/velocity", v, {n, 3});
  out.write("/particles/final/angular_velocity", w, {n, 3});
  out.write("/particles/final/radius", r, {n});
  out.write("/particles/final/id", id, {n});
  out.write("/particles/final/frozen", flag, {n});
}

std::string log_line(const Thermo& t, const Thermo& t0, double rate) {
  const double n = std::max(1, t.n_flowing);
  const double dissipated = t.diss_normal + t.diss_tangential + t.diss_sliding - (t0.diss_normal + t0.diss_tangential + t0.diss_sliding);
  const double residual = dissipated > 0 ? (t.total() - t0.total()) / dissipated : 0.0;
  std::ostringstream o;
  o << "step " << std::setw(9) << t.step << "  t " << std::fixed << std::setprecision(3) << std::setw(9) << t.time
    << std::scientific << std::setprecision(4) << "  KE/N " << t.ke_trans / n << "  rot/N " << t.ke_rot / n
    << std::fixed << std::setprecision(3) << "  z " << t.z_flowing << " (" << t.z_all << " with base)"
    << std::scientific << std::setprecision(2) << "  ledger " << residual << "  " << rate << " p-steps/s";
  return o.str();
}

}  // namespace

RunSummary run_simulation(const RunConfig& c, std::ostream& log) {
  log << format(build_info()) << "\n" << describe(c) << "\n";
  const Scene scene = make_scene(c, log);
  EngineSetup setup = c.setup;
  setup.box = scene.box;
  setup.walls = scene.walls(setup.params);
  Pipeline pipe = make_pipeline(c, setup, scene.particles, log);
  Engine* engine = pipe.engine.get();
  AnalysisStage& analysis = *pipe.analysis;
  log << "engine: " << engine->description() << ", " << scene.particles.n << " particles\n" << analysis.describe() << "\n";

  const std::string tmp = c.output + ".tmp." + std::to_string(::getpid());
  RunSummary summary;
  try {
    Hdf5File out(tmp);
    const BuildInfo b = build_info();
    out.attribute("/", "repose_version", b.version);
    out.attribute("/", "git_hash", b.git_hash);
    out.attribute("/", "kokkos", b.kokkos_version + " " + b.backends);
    out.attribute("/", "execution_space", engine->description());
    out.attribute("/", "mpi", b.mpi_library);
    out.attribute("/", "config", c.text);
    out.attribute("/", "units", "reduced: d = m = g = 1");
    const Thermo t0 = engine->thermo();
    append_thermo(out, t0);
    const auto start = std::chrono::steady_clock::now();
    auto t_line = start;
    long next_sample = analysis.next_sample(0), line_start = 0;
    for (long done = 0; done < c.steps;) {
      const long next_line = std::min(c.steps, (done / c.thermo_every + 1) * c.thermo_every);
      const long target = std::min(next_line, next_sample);
      const bool sampling = target == next_sample;
      engine->run(target - done, sampling);
      done = target;
      if (sampling) {
        analysis.sample(*engine);
        next_sample = analysis.next_sample(done);
      }
      if (done != next_line) continue;
      const auto now = std::chrono::steady_clock::now();
      const Thermo t = engine->thermo();
      const double rate = t.n_flowing * double(done - line_start) / std::max(std::chrono::duration<double>(now - t_line).count(), 1e-9);
      t_line = now;
      line_start = done;
      append_thermo(out, t);
      analysis.write(out);
      out.flush();
      log << log_line(t, t0, rate) << "\n" << std::flush;
      summary.last = t;
    }
    summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double analysis_seconds = 0;
    std::ostringstream timing;
    for (const auto& [name, sec] : analysis.timings()) {
      timing << " " << name << " " << std::fixed << std::setprecision(2) << sec << " s;";
      analysis_seconds += sec;
    }
    if (!analysis.timings().empty())
      log << "analysis time:" << timing.str() << " " << std::setprecision(1)
          << 100.0 * analysis_seconds / std::max(summary.wall_seconds, 1e-9) << "% of the run\n";
    summary.particle_steps_per_second = engine->thermo().n_flowing * double(c.steps) / std::max(summary.wall_seconds, 1e-9);
    summary.n_particles = scene.particles.n;
    write_final(out, engine->host_state());
    out.close();
  } catch (...) {
    std::rename(tmp.c_str(), (c.output + ".partial").c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), c.output.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + c.output);
  log << "wrote " << c.output << " (" << std::fixed << std::setprecision(1) << summary.wall_seconds << " s, "
      << std::scientific << std::setprecision(3) << summary.particle_steps_per_second << " particle-steps/s)\n";
  return summary;
}

}  // namespace repose
