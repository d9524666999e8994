find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(tp_bus bus.cpp bus_clock.cpp service.cpp mission_convert.cpp watchdog.cpp)
target_include_directories(tp_bus PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_bus PUBLIC tp_msgs tp_params tp_time tp_safety tp_guidance tp_config tp_cli CLI11::CLI11
                      PRIVATE PkgConfig::SYSTEMD)
