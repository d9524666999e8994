# tp-station's operator checks and terminal monitor against the simulated stack over Fast DDS.
# Reuses the system tests' process launcher (tests/system/stack.cpp) as it is.
tp_add_gtest(NAME test_system_station LABEL system TIMEOUT 240
             SOURCES test_system_station.cpp
             LIBS tp_systest tp_bus)
target_include_directories(test_system_station PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
add_dependencies(test_system_station tp-plant tp-motor-io tp-fusion tp-guidance tp-control
                 tp-station)
# Starts seven processes: not beside the other system tests.
set_tests_properties(test_system_station PROPERTIES RUN_SERIAL TRUE)
