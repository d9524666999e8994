# Benchmarks: programs that print figures (never timed tests). Built with the project, run by hand
# or by the results command.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_package(CLI11 REQUIRED)
if(TARGET tp_vision AND TARGET tp_camera_sim AND TARGET tp_bus)
  add_executable(bench_vision bench_vision.cpp)
  target_compile_definitions(bench_vision PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_vision PRIVATE tp_bus tp_vision tp_camera_sim CLI11::CLI11)
endif()
# End-to-end vision latency (frame capture -> fused state): starts the real vision stack.
if(TARGET tp-vision AND TARGET tp-camera-sim AND TARGET tp_bus)
  add_executable(bench_vision_latency bench_vision_latency.cpp ../system/stack.cpp)
  target_compile_definitions(bench_vision_latency PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          TP_BUILD_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(bench_vision_latency PRIVATE tp_bus CLI11::CLI11)
  add_dependencies(bench_vision_latency tp-plant tp-motor-io tp-fusion tp-guidance tp-control
                   tp-station tp-camera-sim tp-vision)
endif()
# System benchmarks (issue 5): bus chain latency, control-loop jitter, simulation speed, memory/CPU
# and start-up of the multi-process stack. Each takes --out FILE.md; a smoke test runs each briefly.
if(TARGET tp_bus AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_bus_chain.cpp)
  add_executable(bench_bus_chain bench_bus_chain.cpp)
  target_compile_definitions(bench_bus_chain PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_bus_chain PRIVATE tp_bus CLI11::CLI11)
endif()
if(TARGET tp_bus AND TARGET tp_config AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_loop_jitter.cpp)
  add_executable(bench_loop_jitter bench_loop_jitter.cpp)
  target_compile_definitions(bench_loop_jitter PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_loop_jitter PRIVATE tp_bus tp_config CLI11::CLI11)
endif()
