#include "core/StopSignal.hpp"

#include <signal.h>

#include <csignal>

namespace repose {

namespace {
volatile std::sig_atomic_t received = 0;

extern "C" void on_stop(int sig) {
  if (received != 0) {  // asked twice: stop now, as if no handler were installed
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    return;
  }
  received = sig;
}
}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // file writes under way are not cut short by the signal
  for (int sig : {SIGTERM, SIGINT, SIGUSR1}) sigaction(sig, &action, nullptr);
}

int stop_signal() { return received; }

std::string signal_name(int sig) {
  switch (sig) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGUSR1: return "SIGUSR1";
    default: return "signal " + std::to_string(sig);
  }
}

}  // namespace repose
