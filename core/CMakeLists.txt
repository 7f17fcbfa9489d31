add_library(repose_core
  AtomicFile.cpp
  ChuteScene.cpp
  LammpsData.cpp
  MakeEngine.cpp
)
add_library(Repose::core ALIAS repose_core)
target_include_directories(repose_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/repose>)
target_link_libraries(repose_core PUBLIC Kokkos::kokkos)
target_compile_features(repose_core PUBLIC cxx_std_17)
if(REPOSE_FORCE_SERIAL)
  target_compile_definitions(repose_core PUBLIC REPOSE_FORCE_SERIAL)
endif()
