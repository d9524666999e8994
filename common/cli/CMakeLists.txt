# Command-line conventions shared by every trackpilot binary: exit codes and --version.
find_package(CLI11 REQUIRED)
find_package(Git QUIET)
set(TP_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE TP_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT TP_GIT_REVISION)
    set(TP_GIT_REVISION "unknown")
  endif()
endif()
# The revision is taken when CMake configures (deploy/build.sh configures on every build).
configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(tp_cli ${CMAKE_CURRENT_BINARY_DIR}/version.cpp cli.cpp)
target_include_directories(tp_cli PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_cli PUBLIC CLI11::CLI11)
