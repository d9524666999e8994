# Every binary: --version prints the one version and git revision, a bad option exits 2.
if(TP_BUILD_DDS)
  add_test(NAME test_exit_codes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_exit_codes.sh ${PROJECT_BINARY_DIR}/bin
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_exit_codes PROPERTIES LABELS unit TIMEOUT 120)
endif()
