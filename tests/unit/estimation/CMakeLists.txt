tp_add_gtest(NAME test_estimation_model LABEL unit
  SOURCES test_ekf_params.cpp test_track_model.cpp
  LIBS tp_estimation)
tp_add_gtest(NAME test_estimation_ekf LABEL unit
  SOURCES test_track_ekf.cpp
  LIBS tp_estimation)
tp_add_gtest(NAME test_estimation_sim LABEL unit
  SOURCES test_track_ekf_sim.cpp
  LIBS tp_estimation)
tp_add_gtest(NAME test_nav_validity LABEL unit
  SOURCES test_nav_validity.cpp
  LIBS tp_estimation)
