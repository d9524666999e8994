add_executable(tp-motor-io main.cpp sim_driver.cpp)
target_include_directories(tp-motor-io PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(tp-motor-io PRIVATE tp_bus tp_config)
