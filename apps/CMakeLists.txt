add_executable(repose repose.cpp)
target_link_libraries(repose PRIVATE repose_core CLI11::CLI11)
# `repose plot` runs the plotting script from the source tree, or from its installed place.
# Debian's python3 has h5py and matplotlib; a python3 found first on PATH (pyenv, conda) may not.
set(REPOSE_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with h5py and matplotlib, for repose plot")
target_compile_definitions(repose PRIVATE REPOSE_PYTHON="${REPOSE_PYTHON}"
  REPOSE_PLOT_SCRIPT="$<IF:$<BOOL:${REPOSE_INSTALLED_PLOT}>,${CMAKE_INSTALL_FULL_DATADIR}/repose/repose_plot.py,${PROJECT_SOURCE_DIR}/scripts/repose_plot.py>")
install(FILES ${PROJECT_SOURCE_DIR}/scripts/repose_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/repose)
