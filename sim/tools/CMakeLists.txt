set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_package(CLI11 REQUIRED)
add_executable(tp-soil-curve soil_curve.cpp)
target_link_libraries(tp-soil-curve PRIVATE tp_plant_model tp_cli)
# Open-loop validation runs (Fig. 4-5): plots of the plant's paths and a table.
add_executable(tp-open-loop open_loop.cpp)
target_compile_definitions(tp-open-loop PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tp-open-loop PRIVATE tp_sil tp_plot tp_cli)
