add_executable(tp-fusion main.cpp)
target_link_libraries(tp-fusion PRIVATE tp_bus tp_config)
