find_package(nlohmann_json 3 REQUIRED)
tp_add_gtest(NAME test_eval LABEL unit TIMEOUT 60
  SOURCES test_run_eval.cpp
  LIBS tp_eval nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
