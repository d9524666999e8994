add_library(tp_control slip_curve.cpp track_speed_controller.cpp control_presets.cpp)
target_include_directories(tp_control PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_control PUBLIC tp_params tp_vehicle PRIVATE yaml-cpp)
