if(TARGET tp_security)
  tp_add_gtest(NAME test_security_keystore LABEL unit TIMEOUT 60
    SOURCES test_keystore.cpp LIBS tp_security)
  tp_add_gtest(NAME test_topic_table LABEL unit TIMEOUT 30
    SOURCES test_topic_table.cpp LIBS tp_topics tp_recorder)
endif()
