# The controller comparison as tests: trackpilot against the paper's controller and the baselines
# in the same in-process plant (label sil), and the comparison tools' helpers (label unit).
tp_add_gtest(NAME test_sil_compare LABEL sil TIMEOUT 60 SOURCES test_sil_compare.cpp LIBS tp_bench)
tp_add_gtest(NAME test_bench_tools LABEL unit TIMEOUT 30 SOURCES test_bench_tools.cpp
  LIBS tp_bench)
