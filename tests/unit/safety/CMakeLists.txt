tp_add_gtest(NAME test_input_check LABEL unit TIMEOUT 30
  SOURCES test_input_check.cpp LIBS tp_safety)
