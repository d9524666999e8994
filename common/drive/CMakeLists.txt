add_library(tp_drive command_gate.cpp motor_io_step.cpp)
target_include_directories(tp_drive PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_drive PUBLIC tp_params tp_time tp_region)
