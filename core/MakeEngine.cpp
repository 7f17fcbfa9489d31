// The small explicit set of engine instantiations: {Hooke, Hertz} x {frictionless, Cundall-Strack}
// x {walls, no walls}, for every enabled execution space. A scene pays only for what it uses.
#include <stdexcept>

#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "core/SoftSphereEngine.hpp"

namespace repose {

namespace {
template <class Space, class Law>
std::unique_ptr<Engine> with_walls(const EngineSetup& s, const HostParticles& p,
                                   std::function<void(const std::string&)> warn) {
  if (s.walls.empty()) return std::make_unique<SoftSphereEngine<Space, Law, false>>(s, p, warn);
  return std::make_unique<SoftSphereEngine<Space, Law, true>>(s, p, warn);
}
}  // namespace

template <class Space>
std::unique_ptr<Engine> make_engine(const EngineSetup& s, const HostParticles& p,
                                    std::function<void(const std::string&)> warn) {
  if (s.normal_model == "hooke")
    return s.friction ? with_walls<Space, HookeHistory>(s, p, warn) : with_walls<Space, HookeFrictionless>(s, p, warn);
  if (s.normal_model == "hertz")
    return s.friction ? with_walls<Space, HertzHistory>(s, p, warn) : with_walls<Space, HertzFrictionless>(s, p, warn);
  throw std::invalid_argument("unknown normal contact model '" + s.normal_model + "' (allowed: hooke, hertz)");
}

#define REPOSE_INSTANTIATE(SPACE)                                                              \
  template std::unique_ptr<Engine> make_engine<SPACE>(const EngineSetup&, const HostParticles&, \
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
