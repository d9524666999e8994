tp_add_gtest(NAME test_control_slip_curve LABEL unit TIMEOUT 30
  SOURCES test_slip_curve.cpp LIBS tp_control)
tp_add_gtest(NAME test_control_controller LABEL unit TIMEOUT 30
  SOURCES test_track_speed_controller.cpp test_control_presets.cpp LIBS tp_control tp_vehicle)
