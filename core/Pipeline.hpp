#pragma once
// What a run is made of: the scene (built, or read from a LAMMPS data file) and the pipeline —
// the engine and the analysis stage on the execution space the configuration names, started from
// fresh particles or from a checkpointed state. Shared by `repose run` and `repose sweep`.
#include <functional>
#include <memory>
#include <ostream>

#include "analysis/Analysis.hpp"
#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/EngineState.hpp"
#include "core/RunConfig.hpp"

namespace repose {

// The scene the configuration describes (built, read from a LAMMPS data file, or taken from
// another run's checkpoint), replicated and perturbed as asked.
Scene make_scene(const RunConfig& c, std::ostream& log);

struct Pipeline {
  std::unique_ptr<Engine> engine;
  std::unique_ptr<AnalysisStage> analysis;
  // A fresh analysis stage for `engine` (same space and spec): a sweep starts one per angle.
  std::function<std::unique_ptr<AnalysisStage>(Engine&)> new_analysis;
};

// Start: HostParticles (a new run) or EngineState (a continuation). Throws ConfigError when the
// configured backend is not in this build.
template <class Start>
Pipeline make_pipeline(const RunConfig& c, const EngineSetup& s, const Start& start, std::ostream& log);
// A new run from a scene: its particles, and the springs it carries (kind = "state").
Pipeline make_pipeline(const RunConfig& c, const EngineSetup& s, const Scene& scene, std::ostream& log);

}  // namespace repose
