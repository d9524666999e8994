tp_add_gtest(NAME test_plant_model LABEL unit TIMEOUT 30
  SOURCES test_plant.cpp LIBS tp_plant_model)
tp_add_gtest(NAME test_plant_sensors LABEL unit TIMEOUT 30
  SOURCES test_sensors.cpp LIBS tp_plant_model)
tp_add_gtest(NAME test_plant_open_loop LABEL unit TIMEOUT 30
  SOURCES test_open_loop.cpp LIBS tp_plant_model yaml-cpp)
