add_executable(tp-guidance main.cpp)
target_link_libraries(tp-guidance PRIVATE tp_bus tp_config)
