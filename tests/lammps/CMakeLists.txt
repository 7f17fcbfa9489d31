# Agreement with LAMMPS (Debian package `lammps`), when it is installed.
find_program(REPOSE_LAMMPS_EXECUTABLE NAMES lmp lmp_serial lmp_mpi)
if(NOT REPOSE_LAMMPS_EXECUTABLE)
  message(STATUS "Repose: no LAMMPS found; the LAMMPS agreement test is not built (scripts/bootstrap.sh installs it)")
  return()
endif()
add_executable(test_lammps_agreement test_lammps_agreement.cpp ${PROJECT_SOURCE_DIR}/tests/unit/main.cpp)
target_link_libraries(test_lammps_agreement PRIVATE repose_core GTest::gtest)
target_compile_definitions(test_lammps_agreement PRIVATE
  REPOSE_LAMMPS="${REPOSE_LAMMPS_EXECUTABLE}" REPOSE_LAMMPS_INPUT="${CMAKE_CURRENT_SOURCE_DIR}/chute.in")
add_test(NAME test_lammps_agreement COMMAND test_lammps_agreement)
set_tests_properties(test_lammps_agreement PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false" LABELS lammps)
# `repose export`: a checkpoint as a data file and the particle frames as a dump, read back by LAMMPS.
add_test(NAME test_lammps_export COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_export.sh $<TARGET_FILE:repose>
  ${REPOSE_LAMMPS_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/export_check.in)
set_tests_properties(test_lammps_export PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" LABELS "lammps;cli")
