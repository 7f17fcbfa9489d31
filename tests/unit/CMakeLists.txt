# One GoogleTest program per concept; each runs on every enabled backend (see Backends.hpp).
function(repose_unit_test name)
  add_executable(${name} ${name}.cpp main.cpp)
  target_link_libraries(${name} PRIVATE repose_core GTest::gtest)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false" LABELS unit)
endfunction()

repose_unit_test(test_impacts)
repose_unit_test(test_neighbors)
repose_unit_test(test_determinism)
repose_unit_test(test_conservation)
repose_unit_test(test_stability)
repose_unit_test(test_config)
