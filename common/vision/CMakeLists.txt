# tp_vision: AprilTag detection, camera calibration, the tag map and the plane-constrained vehicle
# pose. Plain C++ (OpenCV, AprilTag 3, Eigen); no DDS, no clocks other than the steady clock that
# times the pipeline stages for the benchmark.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
find_package(apriltag REQUIRED)
add_library(tp_vision detector.cpp tag_family.cpp calibration.cpp tag_map.cpp camera_pose.cpp
                      vehicle_pose.cpp pipeline.cpp pipeline_params.cpp calibrate.cpp)
target_include_directories(tp_vision PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_vision PUBLIC tp_params opencv_core opencv_imgproc opencv_calib3d
                                       opencv_imgcodecs yaml-cpp
                                PRIVATE apriltag::apriltag Eigen3::Eigen)
