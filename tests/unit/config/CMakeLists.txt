tp_add_gtest(NAME test_config LABEL unit TIMEOUT 60
  SOURCES test_process_config.cpp LIBS tp_config tp_plant_model tp_sil)
