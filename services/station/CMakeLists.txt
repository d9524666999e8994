add_executable(tp-station main.cpp station.cpp station_run.cpp)
target_include_directories(tp-station PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(tp-station PRIVATE tp_bus tp_eval)
