# Reads the source tree only (TP_SOURCE_DIR); links nothing of the project.
tp_add_gtest(NAME test_layering LABEL unit TIMEOUT 30 SOURCES test_layering.cpp)
