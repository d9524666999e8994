set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_package(CLI11 REQUIRED)
add_executable(tp-soil-curve soil_curve.cpp)
target_link_libraries(tp-soil-curve PRIVATE tp_plant_model CLI11::CLI11)
