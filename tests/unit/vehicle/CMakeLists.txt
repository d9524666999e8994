tp_add_gtest(NAME test_vehicle_traction LABEL unit TIMEOUT 30
  SOURCES test_traction.cpp LIBS tp_vehicle yaml-cpp)
