tp_add_gtest(NAME test_params LABEL unit TIMEOUT 30
  SOURCES test_params.cpp LIBS tp_params yaml-cpp)
