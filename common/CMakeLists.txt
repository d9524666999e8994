# Algorithm libraries: plain C++, no DDS (tests/unit/test_layering checks it).
foreach(lib cli params time safety vehicle guidance control drive estimation plot eval config baselines vision ident)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
  endif()
endforeach()
# The one library that talks Fast DDS.
if(TP_BUILD_DDS)
  add_subdirectory(bus)
  add_subdirectory(security)
endif()
