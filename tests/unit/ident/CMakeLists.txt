tp_add_gtest(NAME test_ident LABEL unit TIMEOUT 30
  SOURCES test_slip_fit.cpp test_straight_run.cpp LIBS tp_ident tp_control tp_vehicle)
