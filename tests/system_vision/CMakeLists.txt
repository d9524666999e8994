find_package(nlohmann_json REQUIRED)
tp_add_gtest(NAME test_vision_loop LABEL system TIMEOUT 600
             SOURCES test_vision_loop.cpp LIBS tp_systest tp_bus nlohmann_json::nlohmann_json)
add_dependencies(test_vision_loop tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station
                 tp-camera-sim tp-vision)
set_tests_properties(test_vision_loop PROPERTIES RUN_SERIAL TRUE)
