# Comparison and tuning tools: the in-process stack with a pluggable controller.
add_library(tp_bench bench_laws.cpp bench_runner.cpp bench_setup.cpp parallel.cpp report.cpp
                     tuner.cpp)
target_include_directories(tp_bench PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(tp_bench PUBLIC tp_sil tp_baselines Threads::Threads)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_package(CLI11 REQUIRED)
add_executable(tp-compare compare_main.cpp)
target_link_libraries(tp-compare PRIVATE tp_bench tp_cli)
add_executable(tp-tune tune_main.cpp)
target_link_libraries(tp-tune PRIVATE tp_bench tp_cli)
