tp_add_gtest(NAME feasibility_test LABEL unit SOURCES test_feasibility.cpp LIBS tp_guidance)
target_compile_definitions(feasibility_test PRIVATE TP_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
tp_add_gtest(NAME mission_csv_test LABEL unit SOURCES test_mission_csv.cpp LIBS tp_guidance)
tp_add_gtest(NAME region_test LABEL unit SOURCES test_region.cpp LIBS tp_region)
