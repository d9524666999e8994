add_library(tp_safety input_check.cpp)
target_include_directories(tp_safety PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_safety PUBLIC tp_time)
