tp_add_gtest(NAME test_sil_missions LABEL sil TIMEOUT 300 SOURCES test_sil_missions.cpp LIBS tp_sil)
