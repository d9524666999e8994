# The station web server's request and input rules (services/station/web/guard.hpp): no DDS.
if(TARGET tp_station_web_guard)
  find_package(nlohmann_json 3 REQUIRED)
  tp_add_gtest(NAME station_web_guard_test LABEL unit SOURCES test_guard.cpp
               LIBS tp_station_web_guard nlohmann_json::nlohmann_json)
endif()
if(TARGET tp_station_web)
  tp_add_gtest(NAME station_web_security_view_test LABEL unit SOURCES test_security_view.cpp
               LIBS tp_station_web)
endif()
if(TARGET tp_station_web)
  tp_add_gtest(NAME station_readiness_test LABEL unit SOURCES test_readiness.cpp
               LIBS tp_station_web)
endif()
