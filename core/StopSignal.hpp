#pragma once
// A graceful stop on SIGTERM, SIGINT or SIGUSR1: what a batch scheduler sends before a job's time
// limit (Slurm's --signal; mpirun forwards SIGUSR1 to every rank, while on SIGTERM it kills the
// ranks a few seconds later). The handler only records the signal. `repose run` stops at its next
// thermo line with a checkpoint there; `repose sweep` at its next thermo line, its checkpoint
// being the last window's. A second signal ends the process at once.
#include <stdexcept>
#include <string>

namespace repose {

void install_stop_handlers();
int stop_signal();  // the first signal received, 0 if none
std::string signal_name(int signal);

// Thrown where a run stops on a signal, after writing what it resumes from; the program exits
// with 128 + signal, the shell's convention for a process ended by that signal.
struct StopRequested : std::runtime_error {
  StopRequested(int sig, const std::string& what) : std::runtime_error(what), signal(sig) {}
  int signal;
};

}  // namespace repose
