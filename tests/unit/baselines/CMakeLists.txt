tp_add_gtest(NAME test_baselines LABEL unit TIMEOUT 30
  SOURCES test_track_command.cpp test_pure_pursuit.cpp test_stanley.cpp test_los_kinematic.cpp
  LIBS tp_baselines)
