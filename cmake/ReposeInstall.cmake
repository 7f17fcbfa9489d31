# Makes `find_package(Repose)` work for other CMake projects after `cmake --install`.
include(CMakePackageConfigHelpers)
install(TARGETS repose_core repose EXPORT ReposeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir core physics parallel analysis)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/repose/${dir}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT ReposeTargets NAMESPACE Repose:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Repose)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ReposeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ReposeConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Repose)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ReposeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ReposeConfig.cmake ${PROJECT_BINARY_DIR}/ReposeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Repose)
