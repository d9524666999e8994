find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs videoio)
add_executable(tp-vision main.cpp frame_source.cpp)
target_link_libraries(tp-vision PRIVATE tp_bus tp_config tp_vision opencv_videoio opencv_imgcodecs)
