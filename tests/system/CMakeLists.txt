find_package(nlohmann_json REQUIRED)
tp_add_gtest(NAME test_system_stack LABEL system TIMEOUT 600
             SOURCES test_system_stack.cpp LIBS tp_systest tp_bus nlohmann_json::nlohmann_json)
# The processes need the binaries; the tests run one at a time (each starts six processes).
add_dependencies(test_system_stack tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station)
set_tests_properties(test_system_stack PROPERTIES RUN_SERIAL TRUE)
# A standby controller beside the primary: command authority by DDS ownership (real time, ~1 min).
tp_add_gtest(NAME test_system_standby LABEL system TIMEOUT 180
             SOURCES test_system_standby.cpp LIBS tp_systest tp_bus nlohmann_json::nlohmann_json)
add_dependencies(test_system_standby tp-plant tp-motor-io tp-fusion tp-guidance tp-control
                 tp-station)
set_tests_properties(test_system_standby PROPERTIES RUN_SERIAL TRUE)
