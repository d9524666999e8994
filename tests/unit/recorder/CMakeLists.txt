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
if(TARGET tp_recorder)
  # tp-replay's topic filter and domain rules, and its command line (runs the binary).
  tp_add_gtest(NAME test_replay_filter LABEL unit TIMEOUT 60
    SOURCES test_replay_filter.cpp LIBS tp_recorder)
  tp_add_gtest(NAME test_replay_cli LABEL unit TIMEOUT 60
    SOURCES test_replay_cli.cpp LIBS tp_recorder)
  add_dependencies(test_replay_cli tp-replay)
  target_compile_definitions(test_replay_cli PRIVATE TP_REPLAY_BIN="$<TARGET_FILE:tp-replay>"
                                                     TP_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
endif()
