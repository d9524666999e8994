add_executable(tp-station main.cpp station.cpp station_run.cpp)
target_include_directories(tp-station PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(tp-station PRIVATE tp_bus tp_eval)

# The web page (tp-station serve): cpp-httplib (Debian ships it as a library, flags from
# pkg-config) and the page assets compiled into the binary at build time (web/embed.cmake).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
set(_tp_web_assets index.html app.js style.css)
string(REPLACE ";" "," _tp_web_asset_arg "${_tp_web_assets}")
set(_tp_web_asset_files)
foreach(_a ${_tp_web_assets})
  list(APPEND _tp_web_asset_files ${CMAKE_CURRENT_SOURCE_DIR}/web/${_a})
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
          -DASSETS=${_tp_web_asset_arg} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/web
          -P ${CMAKE_CURRENT_SOURCE_DIR}/web/embed.cmake
  DEPENDS ${_tp_web_asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/web/embed.cmake
  COMMENT "Embedding the station web page"
  VERBATIM)
# A library, so that tests start the web server in-process on a private bus
# (tests/system_web); its DDS-free request and input rules (web/guard.cpp) are a library of their
# own for the unit tests (tests/unit/station_web).
add_library(tp_station_web_guard STATIC web/guard.cpp)
target_include_directories(tp_station_web_guard PUBLIC ${PROJECT_SOURCE_DIR}/services)
add_library(tp_station_web STATIC web.cpp readiness.cpp web/params.cpp web/view.cpp
                               ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
target_include_directories(tp_station_web PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(tp_station_web PUBLIC tp_station_web_guard tp_bus tp_eval
                      PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
target_link_libraries(tp-station PRIVATE tp_station_web)

# The terminal monitor's model (no DDS; unit-tested in tests/unit/station_monitor).
target_sources(tp-station PRIVATE monitor_model.cpp)
