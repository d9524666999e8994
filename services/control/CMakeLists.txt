add_executable(tp-control main.cpp)
target_link_libraries(tp-control PRIVATE tp_bus tp_config)
