# The simulated overhead camera: renders the bed, its fixed tags and the vehicle with its tag
# (real AprilTag bitmaps) through a distorting pinhole, plus chessboards for calibration. No DDS.
add_library(tp_camera_sim camera_sim_params.cpp ray_map.cpp image_effects.cpp bed_renderer.cpp
                          chessboard.cpp)
target_include_directories(tp_camera_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tp_camera_sim PUBLIC tp_vision tp_params opencv_core opencv_imgproc
                                           opencv_calib3d)
