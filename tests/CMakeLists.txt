find_package(GTest REQUIRED)
add_subdirectory(unit)
add_subdirectory(lammps)

# find_package(Repose) from an installed tree (host backends only: the consumer uses the host compiler).
if(NOT Kokkos_ENABLE_CUDA)
  add_test(NAME test_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${Kokkos_DIR})
  set_tests_properties(test_install PROPERTIES LABELS install)
endif()
