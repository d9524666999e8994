# Benchmarks: programs that print figures (never timed tests). Built with the project, run by hand
# or by the results command.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_package(CLI11 REQUIRED)
if(TARGET tp_vision AND TARGET tp_camera_sim AND TARGET tp_bus)
  add_executable(bench_vision bench_vision.cpp)
  target_compile_definitions(bench_vision PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_vision PRIVATE tp_bus tp_vision tp_camera_sim CLI11::CLI11)
endif()
