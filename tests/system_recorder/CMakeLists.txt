# The recorder tools against the simulated stack over Fast DDS. Reuses the system tests'
# process launcher (tests/system/stack.cpp) as it is.
find_package(nlohmann_json 3 REQUIRED)
tp_add_gtest(NAME test_system_recorder LABEL system TIMEOUT 180
             SOURCES test_system_recorder.cpp
             LIBS tp_systest tp_recorder nlohmann_json::nlohmann_json)
target_include_directories(test_system_recorder PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
add_dependencies(test_system_recorder tp-plant tp-motor-io tp-fusion tp-guidance tp-control
                 tp-station tp-record tp-replay tp-export tp-plot-run)
# Starts eight processes: not beside the other system tests.
set_tests_properties(test_system_recorder PROPERTIES RUN_SERIAL TRUE)
