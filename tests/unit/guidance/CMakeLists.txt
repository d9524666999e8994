tp_add_gtest(NAME guidance_mission_test LABEL unit SOURCES test_mission.cpp LIBS tp_guidance)
tp_add_gtest(NAME guidance_path_test LABEL unit SOURCES test_path.cpp LIBS tp_guidance)
tp_add_gtest(NAME guidance_los_test LABEL unit SOURCES test_los.cpp LIBS tp_guidance)
tp_add_gtest(NAME guidance_executor_test LABEL unit SOURCES test_executor.cpp LIBS tp_guidance)
tp_add_gtest(NAME guidance_mission_files_test LABEL unit
             SOURCES test_mission_files.cpp test_kinematic_circle.cpp LIBS tp_guidance)
target_compile_definitions(guidance_mission_files_test
                           PRIVATE TP_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
