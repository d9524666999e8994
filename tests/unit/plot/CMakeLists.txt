tp_add_gtest(NAME test_plot LABEL unit TIMEOUT 30
  SOURCES test_plot.cpp LIBS tp_plot opencv_core opencv_imgcodecs)
