// The small explicit set of engine instantiations: {Hooke, Hertz} x {frictionless, Cundall-Strack,
// Cundall-Strack with rolling resistance} x {walls, no walls}, for every enabled execution space. A scene pays only for what it uses.
#include <stdexcept>

#include "core/Engine.hpp"
#include "core/EventDrivenEngine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "core/HybridEngine.hpp"
#include "core/SoftSphereEngine.hpp"

namespace repose {

namespace {
// From fresh particles (HostParticles) or from a checkpoint (EngineState).
template <class Space, class Law, class Start>
std::unique_ptr<Engine> with_walls(const EngineSetup& s, const Start& p,
                                   std::function<void(const std::string&)> warn) {
  if (s.walls.empty()) return std::make_unique<SoftSphereEngine<Space, Law, false>>(s, p, warn);
  return std::make_unique<SoftSphereEngine<Space, Law, true>>(s, p, warn);
}

// The event-driven engine and the hybrid: host spaces only, one process.
template <class Space, class Start>
std::unique_ptr<Engine> event_driven(const EngineSetup& s, const Start& start, std::function<void(const std::string&)> warn) {
  if (s.parallel.comm != MPI_COMM_NULL) {
    int ranks = 1;
    MPI_Comm_size(s.parallel.comm, &ranks);
    if (ranks > 1) throw std::invalid_argument("the event-driven engine runs on one process (launched on " + std::to_string(ranks) + " ranks)");
  }
  if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible) {
    if (s.engine == "hybrid") return std::make_unique<HybridEngine<Space>>(s, start, std::move(warn));
    return std::make_unique<EventDrivenEngine<Space>>(s, start, std::move(warn));
  } else {
    throw std::invalid_argument(std::string("the event-driven engine runs on the host, not on ") + Space::name() +
                                ": choose run.backend = 'serial' or 'openmp'");
  }
}

// The law the setup names, from either kind of start.
template <class Space, class Start>
std::unique_ptr<Engine> with_law(const EngineSetup& s, const Start& start, std::function<void(const std::string&)> warn) {
  if (s.engine == "event_driven" || s.engine == "hybrid") return event_driven<Space>(s, start, std::move(warn));
  if (s.engine != "soft") throw std::invalid_argument("unknown engine '" + s.engine + "' (allowed: soft, event_driven, hybrid)");
  if (s.event_driven.periodic_z) throw std::invalid_argument("periodic z is for the event-driven engine only (the soft-sphere engine is periodic in x and y)");
  const bool rolling = s.params.mu_roll > 0;
  if (rolling && !s.friction) throw std::invalid_argument("rolling resistance (mu_roll > 0) needs friction = true");
  if (s.normal_model == "hooke") {
    if (rolling) return with_walls<Space, HookeRolling>(s, start, warn);
    return s.friction ? with_walls<Space, HookeHistory>(s, start, warn) : with_walls<Space, HookeFrictionless>(s, start, warn);
  }
  if (s.normal_model == "hertz") {
    if (rolling) return with_walls<Space, HertzRolling>(s, start, warn);
    return s.friction ? with_walls<Space, HertzHistory>(s, start, warn) : with_walls<Space, HertzFrictionless>(s, start, warn);
  }
  throw std::invalid_argument("unknown normal contact model '" + s.normal_model + "' (allowed: hooke, hertz)");
}
}  // namespace

template <class Space>
std::unique_ptr<Engine> make_engine(const EngineSetup& s, const HostParticles& p,
                                    std::function<void(const std::string&)> warn) {
  return with_law<Space>(s, p, std::move(warn));
}

template <class Space>
std::unique_ptr<Engine> restore_engine(const EngineSetup& s, const EngineState& st,
                                       std::function<void(const std::string&)> warn) {
  return with_law<Space>(s, st, std::move(warn));
}

#define REPOSE_INSTANTIATE(SPACE)                                                                       \
  template std::unique_ptr<Engine> make_engine<SPACE>(const EngineSetup&, const HostParticles&,          \
                                                      std::function<void(const std::string&)>);          \
  template std::unique_ptr<Engine> restore_engine<SPACE>(const EngineSetup&, const EngineState&,         \
                                                         std::function<void(const std::string&)>);
#ifdef KOKKOS_ENABLE_SERIAL
REPOSE_INSTANTIATE(Kokkos::Serial)
#endif
#ifdef KOKKOS_ENABLE_OPENMP
REPOSE_INSTANTIATE(Kokkos::OpenMP)
#endif
#ifdef KOKKOS_ENABLE_CUDA
REPOSE_INSTANTIATE(Kokkos::Cuda)
#endif

}  // namespace repose
