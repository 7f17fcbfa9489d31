#include "core/Pipeline.hpp"

#include <cmath>

#include "core/BuildInfo.hpp"
#include "core/Checkpoint.hpp"
#include "core/ExecutionSpaces.hpp"
#include "core/GasScene.hpp"
#include "core/ImpactScene.hpp"
#include "core/LammpsData.hpp"
#include "core/SceneEdits.hpp"

namespace repose {

namespace {

// kind = "state": the particles, springs and geometry of the engine state under group `at` of
// another run's checkpoint (its forces are recomputed with this run's settings).
Scene scene_from_state(const RunConfig& c) {
  try {
    return state_scene(c.state_file, c.state_group);
  } catch (const MissingStateGroup& e) {
    throw ConfigError(c.source + ": key 'scene.state_group' is '" + c.state_group + "': " + e.what());
  } catch (const std::runtime_error& e) {
    throw ConfigError(c.source + ": key 'scene.state_file': " + e.what());
  }
}

Scene loaded_scene(const RunConfig& c, std::ostream& log) {
  if (c.scene_kind == "state") {
    Scene s = scene_from_state(c);
    log << "scene: " << s.particles.n << " spheres (" << s.n_base << " frozen) and " << s.history_pairs.size() / 2
        << " tangential springs from " << c.state_file << " (" << c.state_group << "); forces recomputed\n";
    return s;
  }
  if (c.scene_kind == "lammps_data") {
    Scene s = read_lammps_data(c.data_file);
    s.has_floor = !std::isnan(c.floor_z);
    s.floor_z = c.floor_z;
    log << "scene: " << s.particles.n << " spheres (" << s.n_base << " frozen) from " << c.data_file << "\n";
    return s;
  }
  if (c.scene_kind == "impact") {
    Scene s = build_impact(c.impact);
    log << "scene: " << (c.impact.wall ? "a sphere onto a flat wall" : "two spheres") << " of radius " << c.impact.radius
        << " at relative speed " << c.impact.speed << ", " << c.impact.angle_deg << " deg from the normal\n";
    return s;
  }
  if (c.scene_kind == "gas") {
    Gas g = build_gas(c.gas);
    Scene s;
    s.box = g.box;
    s.particles = g.particles;
    s.has_floor = s.has_ceiling = c.gas.walls;
    s.ceiling_z = g.box.hi[2];
    log << "scene: a gas of " << s.particles.n << " spheres at phi = " << c.gas.phi << ", T = " << c.gas.temperature
        << " in a cube of side " << g.box.length(0) << (c.gas.walls ? " between flat walls at z = 0 and z = L" : ", periodic in x, y and z")
        << "\n";
    return s;
  }
  return build_chute(c.chute, [&](const std::string& m) { log << m << "\n"; });
}

}  // namespace

Scene make_scene(const RunConfig& c, std::ostream& log) {
  Scene s = loaded_scene(c, log);
  if (c.replicate[0] * c.replicate[1] > 1) {
    replicate(s, c.replicate[0], c.replicate[1]);
    log << "scene: replicated " << c.replicate[0] << " x " << c.replicate[1] << " over the periodic plane: " << s.particles.n
        << " spheres (" << s.n_base << " frozen) in " << s.box.length(0) << " x " << s.box.length(1) << "\n";
  }
  if (c.velocity_noise > 0) {
    add_velocity_noise(s.particles, c.velocity_noise, c.chute.seed);
    log << "scene: velocity noise uniform in [-" << c.velocity_noise << ", " << c.velocity_noise
        << "] added to every flowing sphere (seed " << c.chute.seed << ")\n";
  }
  return s;
}

Pipeline make_pipeline(const RunConfig& c, const EngineSetup& s, const Scene& scene, std::ostream& log) {
  if (!scene.carries_springs()) return make_pipeline(c, s, scene.particles, log);
  return make_pipeline(c, s, start_state(scene, s.start_step), log);
}

namespace {

template <class Space>
std::unique_ptr<Engine> start_engine(const EngineSetup& s, const HostParticles& p, std::function<void(const std::string&)> w) {
  return make_engine<Space>(s, p, std::move(w));
}
template <class Space>
std::unique_ptr<Engine> start_engine(const EngineSetup& s, const EngineState& st, std::function<void(const std::string&)> w) {
  return restore_engine<Space>(s, st, std::move(w));
}

template <class Space, class Start>
Pipeline make_pipeline_on(const RunConfig& c, const EngineSetup& s, const Start& start, std::ostream& log) {
  Pipeline out;
  out.engine = start_engine<Space>(s, start, [&log](const std::string& m) { log << m << "\n"; });
  const AnalysisSpec spec = c.analysis;
  out.new_analysis = [spec](Engine& e) { return make_analysis<Space>(spec, e); };
  out.analysis = out.new_analysis(*out.engine);
  return out;
}

}  // namespace

template <class Start>
Pipeline make_pipeline(const RunConfig& c, const EngineSetup& s, const Start& start, std::ostream& log) {
  if (c.backend == "serial") {
#ifdef KOKKOS_ENABLE_SERIAL
    return make_pipeline_on<Kokkos::Serial>(c, s, start, log);
#endif
  } else if (c.backend == "openmp") {
#ifdef KOKKOS_ENABLE_OPENMP
    return make_pipeline_on<Kokkos::OpenMP>(c, s, start, log);
#endif
  } else if (c.backend == "cuda") {
#ifdef KOKKOS_ENABLE_CUDA
    return make_pipeline_on<Kokkos::Cuda>(c, s, start, log);
#endif
  } else {
    return make_pipeline_on<DefaultSpace>(c, s, start, log);
  }
  throw ConfigError(c.source + ": key 'run.backend' is '" + c.backend + "', which this build does not have (" +
                    build_info().backends + ")");
}

template Pipeline make_pipeline<HostParticles>(const RunConfig&, const EngineSetup&, const HostParticles&, std::ostream&);
template Pipeline make_pipeline<EngineState>(const RunConfig&, const EngineSetup&, const EngineState&, std::ostream&);

}  // namespace repose
