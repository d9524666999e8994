# The libFuzzer targets (ASan + UBSan) for the project's input parsers. libFuzzer is clang's and
# the main build is g++'s, so the targets are a project of their own (targets/), configured with
# clang++-14 and built into build/fuzz as one step of the main build; it compiles only the
# sources the parsers need. ctest label `fuzz`: each target runs 30 s over its corpus.
option(TP_BUILD_FUZZ "Build the libFuzzer targets (needs clang++-14 and libfuzzer-14-dev)" ON)
if(NOT TP_BUILD_FUZZ OR NOT TP_BUILD_DDS)
  return()
endif()
find_program(TP_FUZZ_CXX clang++-14)
if(NOT TP_FUZZ_CXX)
  message(WARNING "clang++-14 not found: no fuzz targets (deploy/install-deps.sh installs it)")
  return()
endif()

set(TP_FUZZ_TARGETS fuzz_mission_yaml fuzz_mission_csv fuzz_params fuzz_bag fuzz_cdr)
set(TP_FUZZ_DIR ${PROJECT_BINARY_DIR}/fuzz)
set(_byproducts "")
foreach(t ${TP_FUZZ_TARGETS})
  list(APPEND _byproducts ${TP_FUZZ_DIR}/${t})
endforeach()

include(ExternalProject)
# BUILD_ALWAYS: the inner Ninja decides what is out of date (the parsers' sources live outside
# this folder, so the outer build cannot tell).
ExternalProject_Add(tp_fuzz
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/targets
  BINARY_DIR ${TP_FUZZ_DIR}
  PREFIX ${PROJECT_BINARY_DIR}/fuzz-ep
  CMAKE_GENERATOR Ninja
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${TP_FUZZ_CXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${_byproducts})

foreach(t ${TP_FUZZ_TARGETS})
  add_test(NAME ${t}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh ${TP_FUZZ_DIR}/${t}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${TP_FUZZ_DIR}/work-ctest/${t}
                   -max_total_time=30)
  set_tests_properties(${t} PROPERTIES LABELS fuzz TIMEOUT 180)
endforeach()
