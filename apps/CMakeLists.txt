add_executable(repose repose.cpp)
target_link_libraries(repose PRIVATE repose_core)
