tp_add_gtest(NAME test_sil_missions LABEL sil TIMEOUT 300 SOURCES test_sil_missions.cpp LIBS tp_sil)
tp_add_gtest(NAME test_sil_failsafe LABEL sil TIMEOUT 120 SOURCES test_sil_failsafe.cpp LIBS tp_sil)
tp_add_gtest(NAME test_stack_cores LABEL unit TIMEOUT 30 SOURCES test_stack_cores.cpp
  LIBS tp_estimation tp_guidance)
