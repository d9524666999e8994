# Slip-curve identification from runs recorded off the bus: deploy/ident-runs.sh starts the real
# plant, an open-loop track-speed source and the recorder per load, then tp-slip-ident.
tp_add_gtest(NAME test_system_ident LABEL system TIMEOUT 120
             SOURCES test_system_ident.cpp
             LIBS tp_systest tp_control tp_plant_model tp_params)
target_include_directories(test_system_ident PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
add_dependencies(test_system_ident tp-plant tp-record tp-drive-schedule tp-slip-ident tp-soil-curve)
# Three processes at 10x real time: not beside the other system tests.
set_tests_properties(test_system_ident PROPERTIES RUN_SERIAL TRUE)
