# The station's web page (tp-station serve) against the simulated stack over Fast DDS, driven in
# headless Chromium through chromedriver (WebDriver over HTTP from C++). Reuses the system tests'
# process launcher (tests/system/stack.cpp) as it is.
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
tp_add_gtest(NAME test_station_web LABEL system TIMEOUT 180
             SOURCES test_station_web.cpp
             LIBS tp_systest tp_bus PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(test_station_web PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
add_dependencies(test_station_web tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station)
# Six processes and a browser: not beside the other system tests.
set_tests_properties(test_station_web PROPERTIES RUN_SERIAL TRUE)

# The web server in-process on a private domain, against forged samples and cross-site requests
# (no browser, no vehicle stack); also runs tp-station for its exit codes.
tp_add_gtest(NAME test_web_hardening LABEL system TIMEOUT 120
             SOURCES test_web_hardening.cpp
             LIBS tp_systest tp_station_web)
target_include_directories(test_web_hardening PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
add_dependencies(test_web_hardening tp-station)
# Timing assertions (/api/state within 100 ms): not beside other tests.
set_tests_properties(test_web_hardening PROPERTIES LABELS "system;security" RUN_SERIAL TRUE)
