#pragma once
// One run from a configuration: build or read the scene, run the engine, log, write the output.
#include <ostream>
#include <string>

#include "core/EngineSetup.hpp"
#include "core/RunConfig.hpp"

namespace repose {

struct RunSummary {
  Thermo last;
  int n_particles = 0;
  double wall_seconds = 0;
  double particle_steps_per_second = 0;  // flowing particles x steps / wall time of the step loop
};

// Throws ConfigError, NumericalError or std::runtime_error; the output is only ever renamed into
// place complete (a failed run leaves OUTPUT.partial, never a truncated OUTPUT).
// resume: continue from config.checkpoint (same configuration up to run.steps,
// run.checkpoint_every and run.backend), bit for bit as if the run had never stopped.
RunSummary run_simulation(const RunConfig& config, std::ostream& log, bool resume = false);

// `repose run --check`: builds and logs everything a run sets up before its first step (the
// scene, the engine and its time-step check, the analysis stage), then stops; writes nothing.
// Throws what run_simulation throws for a bad configuration or an unstable time step.
void check_run(const RunConfig& config, std::ostream& log);

// The configuration's engine setup for this process: under mpirun, on MPI_COMM_WORLD (the
// configured rank grid checked against the rank count).
EngineSetup process_setup(const RunConfig& config);

// The stop signal (StopSignal.hpp) seen by any rank, on every rank; call on all ranks at once.
int agreed_stop_signal();

}  // namespace repose
