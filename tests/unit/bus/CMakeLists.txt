# Needs the Fast DDS bus (TP_BUILD_DDS=ON).
if(TARGET tp_bus)
  tp_add_gtest(NAME test_bus_convert LABEL unit TIMEOUT 30
    SOURCES test_mission_convert.cpp LIBS tp_bus)
  tp_add_gtest(NAME test_bus_dds LABEL unit TIMEOUT 30
    SOURCES test_bus_dds.cpp LIBS tp_bus)
  tp_add_gtest(NAME test_bus_sample_age LABEL unit TIMEOUT 30
    SOURCES test_sample_age.cpp LIBS tp_bus)
  tp_add_gtest(NAME test_bus_loop_priority LABEL unit TIMEOUT 30
    SOURCES test_loop_priority.cpp LIBS tp_bus)
endif()
