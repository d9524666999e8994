tp_add_gtest(NAME test_sim_tools LABEL unit TIMEOUT 30
  SOURCES test_slip_curve_file.cpp LIBS tp_plant_model tp_control tp_vehicle tp_params)
