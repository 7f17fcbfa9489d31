# MPI tests run under mpirun with 1, 2 and 4 ranks (oversubscribed on small machines; as root,
# Open MPI needs --allow-run-as-root). Each rank gets one OpenMP thread.
# repose_mpi_test(name [ranks...]): default 1, 2 and 4 ranks.
function(repose_mpi_test name)
  add_executable(${name} ${name}.cpp mpi_main.cpp)
  target_link_libraries(${name} PRIVATE repose_core GTest::gtest MPI::MPI_C)
  set(flags ${MPIEXEC_PREFLAGS} --oversubscribe)
  execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(uid STREQUAL "0")
    list(APPEND flags --allow-run-as-root)
  endif()
  set(counts ${ARGN})
  if(NOT counts)
    set(counts 1 2 4)
  endif()
  foreach(ranks ${counts})
    add_test(NAME ${name}_np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${flags} $<TARGET_FILE:${name}>)
    set_tests_properties(${name}_np${ranks} PROPERTIES LABELS mpi PROCESSORS ${ranks}
                         ENVIRONMENT "OMP_NUM_THREADS=1;OMP_PROC_BIND=false")
  endforeach()
endfunction()

repose_mpi_test(test_mpi_replicas)
repose_mpi_test(test_decomposition 1 2 3 4)
repose_mpi_test(test_rank_share)
