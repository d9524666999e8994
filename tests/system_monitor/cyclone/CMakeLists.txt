# tp-cyclone-reader: trackpilot topics read with Eclipse Cyclone DDS (another DDS vendor), with C
# types that Cyclone's idlc generates at build time from the same idl/ files as fastddsgen.
# Needs cyclonedds-dev and cyclonedds-tools (deploy/install-deps.sh installs them); without
# them the reader and test_monitor_cyclone are not built (the message below says so).
find_package(CycloneDDS QUIET)
find_program(TP_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT TARGET CycloneDDS::ddsc OR NOT TP_IDLC)
  message(STATUS "tests/system_monitor: Cyclone DDS or idlc not found: test_monitor_cyclone "
                 "is SKIPPED (not built); install cyclonedds-dev cyclonedds-tools")
  return()
endif()
enable_language(C)

# idlc compiles one file at a time; system.idl's #include "header.idl" becomes
# #include "header.h", so header.idl is generated too (its types, no topic of its own).
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_gen_sources "")
foreach(name header system)
  add_custom_command(
    OUTPUT ${_gen}/${name}.c ${_gen}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
    COMMAND ${TP_IDLC} -l c -I ${PROJECT_SOURCE_DIR}/idl -o ${_gen}
            ${PROJECT_SOURCE_DIR}/idl/${name}.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/${name}.idl ${PROJECT_SOURCE_DIR}/idl/header.idl
    COMMENT "idlc: Cyclone DDS C types from idl/${name}.idl"
    VERBATIM)
  list(APPEND _gen_sources ${_gen}/${name}.c)
endforeach()
# Generated code is not ours to keep warning-free.
set_source_files_properties(${_gen_sources} PROPERTIES COMPILE_OPTIONS "-w")

add_executable(tp-cyclone-reader tp_cyclone_reader.c ${_gen_sources})
set_target_properties(tp-cyclone-reader PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                                   RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_include_directories(tp-cyclone-reader PRIVATE ${_gen})
target_link_libraries(tp-cyclone-reader PRIVATE CycloneDDS::ddsc)
