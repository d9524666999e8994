tp_add_gtest(NAME test_vision_unit LABEL unit
  SOURCES test_vision_unit.cpp test_vision_geometry.cpp
  LIBS tp_vision yaml-cpp)
tp_add_gtest(NAME test_vision_golden LABEL unit
  SOURCES test_vision_golden.cpp
  LIBS tp_vision tp_camera_sim)
tp_add_gtest(NAME test_vision_covariance LABEL unit
  SOURCES test_vision_covariance.cpp
  LIBS tp_vision tp_camera_sim)
tp_add_gtest(NAME test_vision_failures LABEL unit
  SOURCES test_vision_failures.cpp
  LIBS tp_vision tp_camera_sim)
tp_add_gtest(NAME test_vision_ambiguity LABEL unit
  SOURCES test_vision_ambiguity.cpp
  LIBS tp_vision tp_camera_sim)
tp_add_gtest(NAME test_vision_calibrate LABEL unit
  SOURCES test_vision_calibrate.cpp
  LIBS tp_vision tp_camera_sim opencv_imgcodecs)
tp_add_gtest(NAME test_vision_pipeline LABEL unit
  SOURCES test_vision_pipeline.cpp
  LIBS tp_vision tp_camera_sim)
