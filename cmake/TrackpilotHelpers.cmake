# Small helpers shared by every CMakeLists of the project.

# tp_add_gtest(NAME <name> LABEL <unit|sil|system> SOURCES ... LIBS ... [TIMEOUT s])
# Builds a GoogleTest executable and registers it with ctest under the given label.
function(tp_add_gtest)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --gtest_color=no)
  set_tests_properties(${T_NAME} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "TP_SOURCE_DIR=${PROJECT_SOURCE_DIR};TP_BUILD_DIR=${PROJECT_BINARY_DIR}")
endfunction()
