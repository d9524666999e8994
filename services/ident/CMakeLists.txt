find_package(CLI11 REQUIRED)
# Slip-curve identification from recorded runs (tp-slip-ident) and the open-loop track-speed
# source of test-rig runs (tp-drive-schedule).
add_library(tp_ident_bag bag_series.cpp)
target_include_directories(tp_ident_bag PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(tp_ident_bag PUBLIC tp_ident tp_recorder)

add_executable(tp-slip-ident slip_ident_main.cpp)
target_link_libraries(tp-slip-ident PRIVATE tp_ident_bag tp_control tp_config tp_plot tp_cli)

add_executable(tp-drive-schedule drive_schedule_main.cpp)
target_link_libraries(tp-drive-schedule PRIVATE tp_bus tp_plant_model)
