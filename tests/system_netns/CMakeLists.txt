# Across hosts: the vehicle and surface hosts in two network namespaces (needs root, iproute2,
# nftables; skipped otherwise), and checks of the deploy DDS profiles (no root needed).
# The truth recorder runs beside the services in timing-sensitive scenarios: built at the
# project's -O2, not the tests' -O1, so it takes no more CPU than it did.
add_compile_options($<$<CONFIG:RelWithDebInfo,Release>:-O2>)
find_package(nlohmann_json REQUIRED)

add_executable(tp-netns-truth truth_recorder.cpp)
target_link_libraries(tp-netns-truth PRIVATE tp_bus)

tp_add_gtest(NAME test_system_netns LABEL system TIMEOUT 300
             SOURCES test_system_netns.cpp LIBS tp_systest_netns nlohmann_json::nlohmann_json)
target_compile_definitions(test_system_netns PRIVATE
                           TP_NETNS_TRUTH="$<TARGET_FILE:tp-netns-truth>")
add_dependencies(test_system_netns tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station
                 tp-netns-truth)
# Seven processes on two cores and fixed namespace addresses: never beside another system test.
set_tests_properties(test_system_netns PROPERTIES RUN_SERIAL TRUE)

tp_add_gtest(NAME test_deploy_profiles LABEL unit SOURCES test_deploy_profiles.cpp)
target_include_directories(test_deploy_profiles PRIVATE ${PROJECT_SOURCE_DIR}/common)
