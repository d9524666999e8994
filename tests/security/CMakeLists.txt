# DDS Security (label security): a keystore made at test time by tp-keys, the secured stack and
# the attacks of README "DDS Security".
find_package(nlohmann_json REQUIRED)
tp_add_gtest(NAME test_security_stack LABEL security TIMEOUT 600
             SOURCES test_security_stack.cpp
             LIBS tp_systest tp_bus nlohmann_json::nlohmann_json)
add_dependencies(test_security_stack tp-keys tp-plant tp-motor-io tp-fusion tp-guidance tp-control
                 tp-station)
set_tests_properties(test_security_stack PROPERTIES RUN_SERIAL TRUE)
# Two hosts in network namespaces, an eavesdropper on the tether (root; skipped otherwise).
tp_add_gtest(NAME test_security_netns LABEL security TIMEOUT 600
             SOURCES test_security_netns.cpp
             LIBS tp_systest_netns tp_bus nlohmann_json::nlohmann_json)
add_dependencies(test_security_netns tp-keys tp-plant tp-motor-io tp-fusion tp-guidance tp-control
                 tp-station)
set_tests_properties(test_security_netns PROPERTIES RUN_SERIAL TRUE)
