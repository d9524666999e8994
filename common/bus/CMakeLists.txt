find_package(CLI11 REQUIRED)
add_library(tp_bus bus.cpp bus_clock.cpp service.cpp mission_convert.cpp)
target_include_directories(tp_bus PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_bus PUBLIC tp_msgs tp_params tp_time tp_safety tp_guidance tp_config tp_cli CLI11::CLI11)
