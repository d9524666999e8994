add_library(tp_config process_config.cpp)
target_include_directories(tp_config PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_config PUBLIC tp_control tp_drive tp_estimation tp_guidance)
