find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# The topic table (who writes and reads what): no DDS, so the keystore tool and tests use it alone.
add_library(tp_topics topic_table.cpp)
target_include_directories(tp_topics PUBLIC ${PROJECT_SOURCE_DIR}/common)
add_library(tp_bus bus.cpp security.cpp bus_clock.cpp service.cpp mission_convert.cpp watchdog.cpp)
target_include_directories(tp_bus PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_bus PUBLIC tp_topics tp_security tp_msgs tp_params tp_time tp_safety tp_guidance tp_config tp_cli CLI11::CLI11
                      PRIVATE PkgConfig::SYSTEMD)
