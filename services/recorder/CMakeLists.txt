find_package(SQLite3 REQUIRED)

# The run file (SQLite): no DDS, unit-tested on its own.
add_library(tp_recorder_bag bag.cpp)
target_include_directories(tp_recorder_bag PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(tp_recorder_bag PUBLIC SQLite::SQLite3)

# Topic types <-> bag payloads, CSV export, run reconstruction, recording and replay.
add_library(tp_recorder topic_table.cpp csv_fields.cpp export.cpp run_data.cpp recorder.cpp
                        replay.cpp)
target_link_libraries(tp_recorder PUBLIC tp_recorder_bag tp_bus tp_eval)

add_executable(tp-record record_main.cpp)
target_link_libraries(tp-record PRIVATE tp_recorder)
add_executable(tp-replay replay_main.cpp)
target_link_libraries(tp-replay PRIVATE tp_recorder)
add_executable(tp-export export_main.cpp)
target_link_libraries(tp-export PRIVATE tp_recorder)
add_executable(tp-plot-run plot_main.cpp)
target_link_libraries(tp-plot-run PRIVATE tp_recorder)
