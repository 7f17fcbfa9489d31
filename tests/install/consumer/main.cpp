// A downstream project: find_package(Repose) after cmake --install, then a one-particle run
// whose drift (x = v t) it checks.
#include <core/BuildInfo.hpp>
#include <core/Engine.hpp>
#include <core/ExecutionSpaces.hpp>
#include <cmath>
#include <iostream>
int main(int argc, char** argv) {
  Kokkos::ScopeGuard g(argc, argv);
  std::cout << repose::format(repose::build_info()) << "\n";
  repose::EngineSetup s; s.gravity = {0.0, 0.0};
  repose::HostParticles p(1); p.radius(0) = 0.5; p.mass(0) = 1; p.x(0, 2) = 5; p.v(0,0) = 1;
  auto e = repose::make_engine<repose::DefaultSpace>(s, p);
  e->run(100);
  const double x = e->host_state().x(0, 0);
  std::cout << "x after 100 steps: " << x << "\n";
  return std::abs(x - 0.01) < 1e-12 ? 0 : 1;
}
