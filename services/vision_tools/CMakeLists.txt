# tp-calibrate: camera intrinsics and distortion from chessboard images, written in OpenCV's
# calibration file format (what the vision service reads). No DDS.
add_executable(tp-calibrate calibrate_main.cpp)
target_link_libraries(tp-calibrate PRIVATE tp_vision tp_cli opencv_imgcodecs)
set_target_properties(tp-calibrate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
