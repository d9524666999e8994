set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_executable(tp-plant main.cpp)
target_link_libraries(tp-plant PRIVATE tp_bus tp_plant_model tp_guidance)
