# Monitoring tools see the bus: tshark's RTPS dissector lists topics and types, a Cyclone DDS
# reader decodes a topic, and Fast DDS statistics flow when switched on (and not when off).
# Domains 225 (tshark), 226 (Cyclone), 227 (statistics).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cyclone/CMakeLists.txt)
  add_subdirectory(cyclone)
endif()

foreach(name tshark types statistics)
  tp_add_gtest(NAME test_monitor_${name} LABEL system TIMEOUT 60
               SOURCES test_monitor_${name}.cpp
               LIBS tp_systest tp_bus)
  target_include_directories(test_monitor_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
endforeach()
add_dependencies(test_monitor_tshark tp-plant tp-motor-io tp-fusion)
add_dependencies(test_monitor_statistics tp-plant)
add_dependencies(test_monitor_types tp-plant)
# Both on domain 225: the capture must not see the other's participants.
set_tests_properties(test_monitor_tshark test_monitor_types PROPERTIES RESOURCE_LOCK tp_domain_225)

if(TARGET tp-cyclone-reader)
  tp_add_gtest(NAME test_monitor_cyclone LABEL system TIMEOUT 60
               SOURCES test_monitor_cyclone.cpp
               LIBS tp_systest tp_bus)
  target_include_directories(test_monitor_cyclone PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
  add_dependencies(test_monitor_cyclone tp-plant tp-cyclone-reader)
endif()
