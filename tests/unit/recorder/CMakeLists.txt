# The recorder (services/recorder) is built with the Fast DDS bus (TP_BUILD_DDS=ON).
if(TARGET tp_recorder_bag)
  # The run file alone: SQLite, no DDS.
  tp_add_gtest(NAME test_recorder_bag LABEL unit TIMEOUT 60
    SOURCES test_bag.cpp LIBS tp_recorder_bag)
endif()
if(TARGET tp_recorder)
  tp_add_gtest(NAME test_recorder_codec LABEL unit TIMEOUT 60
    SOURCES test_recorder_codec.cpp LIBS tp_recorder)
endif()
