set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_executable(tp-camera-sim main.cpp)
target_link_libraries(tp-camera-sim PRIVATE tp_bus tp_config tp_camera_sim)
