#pragma once
// The run-time face of an engine: the driver, the analysis stage and the tests talk to this
// interface; make_engine() picks one of the compiled instantiations of SoftSphereEngine.
#include <functional>
#include <memory>
#include <string>

#include "core/EngineSetup.hpp"
#include "core/EngineState.hpp"
#include "core/Particles.hpp"

namespace repose {

class Engine {
 public:
  virtual ~Engine() = default;
  // record_contacts: the last step also stores every contact's force for the analysis stage.
  virtual void run(long steps, bool record_contacts = false) = 0;
  virtual Thermo thermo() = 0;
  // Every particle (gathered from all ranks under MPI), and only this rank's.
  virtual HostParticles host_state() const = 0;
  virtual HostParticles owned_particles() const = 0;
  // The whole state for a checkpoint; restore_engine() continues from it bit for bit.
  virtual EngineState state() const = 0;
  virtual void set_gravity(const Gravity& g) = 0;
  virtual const EngineSetup& setup() const = 0;
  virtual long step() const = 0;
  virtual int neighbor_builds() const = 0;
  virtual std::string description() const = 0;
  std::function<void(const std::string&)> warn = [](const std::string&) {};
};

// Chooses the instantiation (normal model x friction x walls) that the setup asks for, on the
// execution space Space, and initialises it from the host particles (forces computed, time step
// checked against the contact time).
template <class Space>
std::unique_ptr<Engine> make_engine(const EngineSetup& setup, const HostParticles& particles,
                                    std::function<void(const std::string&)> warn = {});

// An engine that continues from a checkpointed state (no force evaluation: the saved forces are
// the ones the next half-kick needs).
template <class Space>
std::unique_ptr<Engine> restore_engine(const EngineSetup& setup, const EngineState& state,
                                       std::function<void(const std::string&)> warn = {});

}  // namespace repose
