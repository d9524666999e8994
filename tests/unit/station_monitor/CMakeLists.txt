# The station's terminal monitor logic has no DDS in it: compiled here from its source.
tp_add_gtest(NAME station_monitor_test LABEL unit
             SOURCES test_monitor_model.cpp ${PROJECT_SOURCE_DIR}/services/station/monitor_model.cpp)
target_include_directories(station_monitor_test PRIVATE ${PROJECT_SOURCE_DIR}/services)
