cmake_minimum_required(VERSION 3.20)
project(trackpilot VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# RelWithDebInfo keeps line tables and function names (-g1): enough for backtraces, perf and
# sanitizer reports, and the build takes about 40 % less time than with full debug info (one
# test file: 44 s at -O2 -g, 25 s at -O2 -g1). -DTP_DEBUG_INFO=-g for gdb with locals.
set(TP_DEBUG_INFO "-g1" CACHE STRING "Debug information of RelWithDebInfo builds (-g1 or -g)")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 ${TP_DEBUG_INFO} -DNDEBUG")

option(TP_BUILD_DDS "Build the Fast DDS bus, services and system tests" ON)
option(TP_BUILD_TESTS "Build the tests" ON)
set(TP_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TrackpilotHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
if(TP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

if(TP_SANITIZE)
  add_compile_options(-fsanitize=${TP_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${TP_SANITIZE})
endif()

# Project code is warning-free; generated code (idl/) switches these off for itself.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Werror)

add_subdirectory(common)
add_subdirectory(sim)
if(TP_BUILD_DDS)
  add_subdirectory(idl)
  add_subdirectory(services)
endif()
if(TP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
