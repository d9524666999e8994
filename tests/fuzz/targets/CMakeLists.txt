# The libFuzzer targets: a project of its own, configured with clang++-14 (libFuzzer is clang's)
# into build/fuzz by tests/fuzz/CMakeLists.txt (or by deploy/fuzz.sh). It compiles only what the
# parsers under test need, with ASan + UBSan and coverage instrumentation; nothing else of the
# project is built here.
cmake_minimum_required(VERSION 3.20)
project(trackpilot_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

get_filename_component(TP_TOP ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
set(C ${TP_TOP}/common)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Threads REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Every object is instrumented; UB aborts (a finding) instead of printing and going on. -O1 with
# line tables, as libFuzzer's documentation builds: findings still name file:line, and this tree
# builds in about a fifth less time than at -O2 -g.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG")
set(TP_FUZZ_SAN address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${TP_FUZZ_SAN} -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=${TP_FUZZ_SAN})

# Topic types, generated the way idl/CMakeLists.txt does it (the fuzz tree has its own copy).
set(TP_IDL_FILES header drive nav mission system camera test_rig)
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/idl/gen)
set(GEN_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/idl/gen_include)
set(_sources "")
set(_idl_paths "")
foreach(name ${TP_IDL_FILES})
  list(APPEND _idl_paths ${TP_TOP}/idl/${name}.idl)
  foreach(suffix "" PubSubTypes TypeObject)
    list(APPEND _sources ${GEN}/${name}${suffix}.cxx)
  endforeach()
endforeach()
add_custom_command(
  OUTPUT ${_sources}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${GEN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}
  COMMAND ${FASTDDSGEN} -typeobject -replace -I ${TP_TOP}/idl -d ${GEN} ${_idl_paths}
  DEPENDS ${_idl_paths}
  COMMENT "fastddsgen: generating topic types for the fuzz targets"
  VERBATIM)
add_library(fz_msgs STATIC ${_sources})
target_compile_options(fz_msgs PRIVATE -w)
file(MAKE_DIRECTORY ${GEN_INCLUDE})
file(CREATE_LINK ${GEN} ${GEN_INCLUDE}/msg SYMBOLIC)
target_include_directories(fz_msgs SYSTEM PUBLIC ${GEN_INCLUDE} ${GEN})
target_link_libraries(fz_msgs PUBLIC fastrtps fastcdr)

# The project sources the parsers need. Their warnings are the main (g++) build's business.
add_library(fz_params STATIC ${C}/params/params.cpp)
target_include_directories(fz_params PUBLIC ${C})
target_link_libraries(fz_params PUBLIC yaml-cpp)

add_library(fz_guidance STATIC
  ${C}/guidance/region.cpp ${C}/guidance/mission.cpp ${C}/guidance/mission_yaml.cpp
  ${C}/guidance/mission_csv.cpp ${C}/guidance/path.cpp ${C}/guidance/los.cpp
  ${C}/guidance/executor.cpp)
target_link_libraries(fz_guidance PUBLIC fz_params)

file(GLOB _vehicle CONFIGURE_DEPENDS ${C}/vehicle/*.cpp)
file(GLOB _estimation CONFIGURE_DEPENDS ${C}/estimation/*.cpp)
add_library(fz_config STATIC
  ${C}/config/process_config.cpp ${_vehicle} ${_estimation} ${C}/time/clock.cpp
  ${C}/control/slip_curve.cpp ${C}/control/track_speed_controller.cpp
  ${C}/control/control_presets.cpp ${C}/drive/command_gate.cpp ${C}/drive/motor_io_step.cpp)
target_link_libraries(fz_config PUBLIC fz_guidance Eigen3::Eigen Threads::Threads)

add_library(fz_bus STATIC ${C}/bus/mission_convert.cpp)
target_include_directories(fz_bus PUBLIC ${TP_TOP}/services)
target_link_libraries(fz_bus PUBLIC fz_msgs fz_guidance)

set(R ${TP_TOP}/services/recorder)
add_library(fz_recorder STATIC ${R}/bag.cpp ${R}/csv_fields.cpp ${R}/topic_table.cpp)
target_link_libraries(fz_recorder PUBLIC fz_bus SQLite::SQLite3)

# One executable per parser. Our own code here is warning-free like the rest of the project.
function(tp_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

tp_fuzzer(fuzz_mission_yaml fz_guidance)
tp_fuzzer(fuzz_mission_csv fz_guidance)
tp_fuzzer(fuzz_params fz_config)
target_compile_definitions(fuzz_params PRIVATE TP_FUZZ_CONFIG_DIR="${TP_TOP}/deploy/config")
tp_fuzzer(fuzz_bag fz_recorder)
tp_fuzzer(fuzz_cdr fz_recorder)

# Writes the CDR and bag seeds of tests/fuzz/corpus (run by hand when a topic type changes).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_compile_options(fuzz_make_seeds PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)
target_link_libraries(fuzz_make_seeds PRIVATE fz_recorder)
