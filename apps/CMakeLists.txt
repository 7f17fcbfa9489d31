add_executable(repose repose.cpp)
target_link_libraries(repose PRIVATE repose_core CLI11::CLI11)
# `repose plot` runs the plotting script from the source tree, or from its installed place.
target_compile_definitions(repose PRIVATE
  REPOSE_PLOT_SCRIPT="$<IF:$<BOOL:${REPOSE_INSTALLED_PLOT}>,${CMAKE_INSTALL_FULL_DATADIR}/repose/repose_plot.py,${PROJECT_SOURCE_DIR}/scripts/repose_plot.py>")
install(FILES ${PROJECT_SOURCE_DIR}/scripts/repose_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/repose)
