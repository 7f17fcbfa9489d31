add_library(repose_core
  AtomicFile.cpp
  BuildInfo.cpp
  Checkpoint.cpp
  CheckpointFile.cpp
  ChuteScene.cpp
  ConfigReader.cpp
  GasScene.cpp
  HardSphereSystem.cpp
  Hdf5File.cpp
  ImpactScene.cpp
  Hdf5Reader.cpp
  LammpsData.cpp
  LammpsExport.cpp
  MakeEngine.cpp
  OutputPaths.cpp
  OverlapRemoval.cpp
  ParticleFrames.cpp
  Pipeline.cpp
  RunConfig.cpp
  SceneEdits.cpp
  Simulation.cpp
  StopSignal.cpp
  ../analysis/AngleSweep.cpp
  ../analysis/MakeAnalysis.cpp
  ../analysis/PairCorrelator.cpp
  ../parallel/Decomposition.cpp
  ../parallel/GatherState.cpp
)
add_library(Repose::core ALIAS repose_core)
target_include_directories(repose_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/repose>)
target_link_libraries(repose_core PUBLIC Kokkos::kokkos MPI::MPI_C ${HDF5_C_LIBRARIES}
                                  PRIVATE tomlplusplus::tomlplusplus)
target_include_directories(repose_core PUBLIC ${HDF5_C_INCLUDE_DIRS})
# The C API of MPI only: no deprecated C++ bindings to link.
target_compile_definitions(repose_core PUBLIC ${HDF5_C_DEFINITIONS} OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_compile_features(repose_core PUBLIC cxx_std_17)
if(REPOSE_FORCE_SERIAL)
  target_compile_definitions(repose_core PUBLIC REPOSE_FORCE_SERIAL)
endif()

# toml++ does not compile under nvcc: the one file that includes it is host code.
if(Kokkos_ENABLE_CUDA)
  set_source_files_properties(ConfigReader.cpp PROPERTIES COMPILE_OPTIONS --host-only)
endif()

# The commit stamp is taken at every build (cmake/ReposeGitHash.cmake), not at configure time.
set(repose_git_header ${CMAKE_CURRENT_BINARY_DIR}/generated/ReposeGitHash.h)
add_custom_target(repose_git_hash
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${repose_git_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/ReposeGitHash.cmake
  BYPRODUCTS ${repose_git_header} VERBATIM)
add_dependencies(repose_core repose_git_hash)
target_include_directories(repose_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_source_files_properties(BuildInfo.cpp PROPERTIES OBJECT_DEPENDS ${repose_git_header} COMPILE_DEFINITIONS
  "REPOSE_VERSION=\"${PROJECT_VERSION}\";REPOSE_TARGET_CPU=\"${REPOSE_TARGET_CPU}\"")
