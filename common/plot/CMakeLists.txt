add_library(tp_plot plot.cpp)
target_include_directories(tp_plot PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_plot PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
