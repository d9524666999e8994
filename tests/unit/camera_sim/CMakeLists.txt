tp_add_gtest(NAME test_camera_sim LABEL unit
  SOURCES test_camera_sim.cpp
  LIBS tp_camera_sim tp_vision)
