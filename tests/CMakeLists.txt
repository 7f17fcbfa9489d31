find_package(GTest REQUIRED)
add_subdirectory(unit)
add_subdirectory(lammps)
add_subdirectory(mpi)

# find_package(Repose) from an installed tree (host backends only: the consumer uses the host compiler).
if(NOT Kokkos_ENABLE_CUDA)
  add_test(NAME test_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${Kokkos_DIR})
  set_tests_properties(test_install PROPERTIES LABELS install)
endif()

# Asking for a backend the Kokkos found lacks fails at configure time, with a message.
foreach(backend CUDA OPENMP)
  if(NOT Kokkos_ENABLE_${backend})
    add_test(NAME test_configure_refuses_${backend}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/configure/refuses_missing_backend.sh ${PROJECT_SOURCE_DIR} ${Kokkos_DIR} ${backend})
    set_tests_properties(test_configure_refuses_${backend} PROPERTIES LABELS configure)
  endif()
endforeach()

# The `repose` program end to end (run, output, plot, bad input).
add_test(NAME test_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:repose> ${PROJECT_SOURCE_DIR})
set_tests_properties(test_cli PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=2")
# Every example configuration passes `repose run --check` (or `sweep --check`) and writes nothing.
add_test(NAME test_examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_examples.sh $<TARGET_FILE:repose> ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(test_examples PROPERTIES LABELS cli)

# The analysis stage gives the same results on every host backend (up to reduction rounding).
if(Kokkos_ENABLE_SERIAL AND Kokkos_ENABLE_OPENMP)
  add_test(NAME test_analysis_backends_agree COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_backends_agree.sh $<TARGET_FILE:repose>)
  set_tests_properties(test_analysis_backends_agree PROPERTIES LABELS analysis)
endif()

# The flow rule's Pouliquen fit recovers a known law from synthetic sweep outputs.
add_test(NAME test_flow_rule COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_flow_rule.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_flow_rule PROPERTIES LABELS analysis)
# The oscillation period of z(t) and the pile height from synthetic run outputs.
add_test(NAME test_period COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_period.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_period PROPERTIES LABELS analysis)
# The Bagnold fit, mu(I) and the momentum balance of sweep stages from synthetic closed-form profiles.
add_test(NAME test_rheology COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_rheology.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_rheology PROPERTIES LABELS analysis)
# A flow across a chain of holds, each on its own clock, put on one clock and cut into segments.
add_test(NAME test_history COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_history.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_history PROPERTIES LABELS analysis)
# The momentum balance of a ramp: the basal friction from vx against a depth-averaged model.
add_test(NAME test_ramp_balance COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_ramp_balance.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_ramp_balance PROPERTIES LABELS analysis)
# A ramp's level crossings, angles and slips against closed-form KE/N rows.
add_test(NAME test_ramp_events COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_ramp_events.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_ramp_events PROPERTIES LABELS analysis)
# The structure of a pile at rest (phi, z, rattlers, friction mobilisation) against a lattice with known answers.
add_test(NAME test_pile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_pile.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_pile PROPERTIES LABELS analysis)
# A pile's response to a step in theta (period, first peak, settled displacement, overshoot, creep) against a known damped ring.
add_test(NAME test_step COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_step.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_step PROPERTIES LABELS analysis)
# The size comparison table (KE, z, the oscillation's period and amplitude, tau_c) against known signals.
add_test(NAME test_compare COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_compare.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_compare PROPERTIES LABELS analysis)
# tau_c, the 1/e time of C(t)'s envelope, against exponential and damped-oscillation closed forms,
# and the paper's two fits of tau_c(theta - theta_r) against exact data.
add_test(NAME test_tau_c COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_tau_c.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_tau_c PROPERTIES LABELS analysis)
# The per-stage observables table of a sweep (z, the swings of C(t) and F(t), P(f), the MSD's plateau).
add_test(NAME test_stages COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_stages.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_stages PROPERTIES LABELS analysis)
# The elastic mode's coherence time from z(t) against noise-driven damped oscillators of known damping.
add_test(NAME test_mode COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_mode.sh ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(test_mode PROPERTIES LABELS analysis)

# Runs killed with SIGKILL and resumed from their checkpoints end bit for bit like uninterrupted ones.
add_test(NAME test_restart COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_restart.sh $<TARGET_FILE:repose>)
set_tests_properties(test_restart PROPERTIES LABELS cli)
# Checkpoints from before a thermo column existed resume, the column "not recorded" for their rows.
add_test(NAME test_old_checkpoints COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_old_checkpoints.sh $<TARGET_FILE:repose>)
set_tests_properties(test_old_checkpoints PROPERTIES LABELS cli)
add_test(NAME test_state_scene COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_state_scene.sh $<TARGET_FILE:repose>)
set_tests_properties(test_state_scene PROPERTIES LABELS cli)

# ParaView opens the particle frames and the contact network (when pvpython is installed:
# scripts/bootstrap.sh installs Debian's paraview and python3-paraview).
find_program(REPOSE_PVPYTHON pvpython)
if(REPOSE_PVPYTHON)
  add_test(NAME test_paraview COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview/test_paraview.sh $<TARGET_FILE:repose> ${REPOSE_PVPYTHON})
  set_tests_properties(test_paraview PROPERTIES LABELS paraview)
endif()

# `repose sweep`: theta_r bracketed and bisected, theta_m found by raising, the tau_c fits plotted.
# `repose run` under mpirun (Open MPI refuses root without this flag; fine in containers and CI).
set(repose_mpi_flags ${MPIEXEC_PREFLAGS} --oversubscribe)
execute_process(COMMAND id -u OUTPUT_VARIABLE repose_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(repose_uid STREQUAL "0")
  list(APPEND repose_mpi_flags --allow-run-as-root)
endif()
add_test(NAME test_mpi_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi_run.sh $<TARGET_FILE:repose>
         ${MPIEXEC_EXECUTABLE} ${repose_mpi_flags})
set_tests_properties(test_mpi_run PROPERTIES LABELS "cli;mpi")

# `repose sweep` under mpirun: the one-process sweep's decisions and results, and a stop resumed.
add_test(NAME test_mpi_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi_sweep.sh $<TARGET_FILE:repose>
         ${MPIEXEC_EXECUTABLE} ${repose_mpi_flags})
set_tests_properties(test_mpi_sweep PROPERTIES LABELS "cli;mpi")

# The event-driven engine end to end: a rough gas with analysis, resumed bit for bit; bad keys.
add_test(NAME test_event_driven_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_event_driven_run.sh $<TARGET_FILE:repose>)
set_tests_properties(test_event_driven_run PROPERTIES LABELS cli)

# The hybrid end to end: soft to hard, hard to soft (resumed across the switch bit for bit), collapse.
add_test(NAME test_hybrid_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hybrid_run.sh $<TARGET_FILE:repose>)
set_tests_properties(test_hybrid_run PROPERTIES LABELS cli)

# A binary impact in SI units against the closed forms; SI without its scales is refused.
add_test(NAME test_impact_si COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_impact_si.sh $<TARGET_FILE:repose> ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(test_impact_si PROPERTIES LABELS cli)

add_test(NAME test_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:repose>)
set_tests_properties(test_sweep PROPERTIES LABELS cli)

add_test(NAME test_sweep_hold COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep_hold.sh $<TARGET_FILE:repose>)
set_tests_properties(test_sweep_hold PROPERTIES LABELS cli)
add_test(NAME test_sweep_tilt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep_tilt.sh $<TARGET_FILE:repose>)
set_tests_properties(test_sweep_tilt PROPERTIES LABELS cli)
add_test(NAME test_sweep_lower COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep_lower.sh $<TARGET_FILE:repose>)
set_tests_properties(test_sweep_lower PROPERTIES LABELS cli)
# sweep.steady_test = "relaxation": every window's decision against an independent fit.
add_test(NAME test_sweep_relaxation COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep_relaxation.sh $<TARGET_FILE:repose>)
set_tests_properties(test_sweep_relaxation PROPERTIES LABELS cli)
