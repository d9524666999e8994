# Fault-injection suite (label fault): the real vehicle processes at 1x real time on the system
# clock, with faults injected (signals, wall-clock steps, forged publishers, nftables and an NFQUEUE
# delay tool across two network namespaces). Each scenario is its own ctest test, run one at a
# time; deploy/fault-repeat.sh runs every one ten times and prints a table.
# The probe, forger and delay tool run beside the services in timing-sensitive scenarios: built at
# the project's -O2, not the tests' -O1, so they take no more CPU than they did.
add_compile_options($<$<CONFIG:RelWithDebInfo,Release>:-O2>)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NFQ REQUIRED IMPORTED_TARGET libnetfilter_queue)
find_package(CLI11 REQUIRED)

add_executable(tp-fault-probe probe.cpp)
target_link_libraries(tp-fault-probe PRIVATE tp_bus)
add_executable(tp-fault-forge forge.cpp)
target_link_libraries(tp-fault-forge PRIVATE tp_bus)
add_executable(tp-nfq-delay nfq_delay.cpp)
target_link_libraries(tp-nfq-delay PRIVATE PkgConfig::NFQ CLI11::CLI11)

# The fault rig (rig.cpp over the system tests' Process and HostPair), compiled once.
add_library(tp_faultrig STATIC rig.cpp)
target_link_libraries(tp_faultrig PUBLIC tp_systest_netns nlohmann_json::nlohmann_json)
target_compile_definitions(tp_faultrig PUBLIC
                           TP_FAULT_PROBE="$<TARGET_FILE:tp-fault-probe>"
                           TP_FAULT_FORGE="$<TARGET_FILE:tp-fault-forge>"
                           TP_NFQ_DELAY="$<TARGET_FILE:tp-nfq-delay>")

# A test program on the fault rig.
function(tp_fault_test_exe name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tp_faultrig GTest::gtest GTest::gtest_main)
  add_dependencies(${name} tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station
                   tp-fault-probe tp-fault-forge tp-nfq-delay)
endfunction()

tp_fault_test_exe(test_fault test_fault.cpp)

# One ctest test per scenario (the table's rows).
set(_fault_tests
    Fault/KillOrStop.TracksStopAndStayStoppedUntilTheOperator/controlKill
    Fault/KillOrStop.TracksStopAndStayStoppedUntilTheOperator/controlStop
    Fault/KillOrStop.TracksStopAndStayStoppedUntilTheOperator/guidanceKill
    Fault/KillOrStop.TracksStopAndStayStoppedUntilTheOperator/guidanceStop
    Fault.ForgedRunningStatusAndTrackCommandsMoveNothing
    Fault.SilentEncodersAreNamedInFusionsHealth
    Fault.FixStreamStoppedHoldsUntilTenFixesAndAResume
    Fault.WallClockStepsChangeNoPeriod
    Fault.PoisonedSamplesOnEveryTopicAreRejected
    Fault.MissionPastTheRegionStopsInsideTheMargin
    Fault.MissionPastGuidancesRegionIsRefusedOnTheVehicle
    Fault.RunBeyondTheToleranceIsReportedDegraded
    Fault/Partition.PausesWithinTheLinkTimeoutAndStaysPausedUntilResume/SurfaceToVehicle
    Fault/Partition.PausesWithinTheLinkTimeoutAndStaysPausedUntilResume/VehicleToSurface
    Tether.FlappingLinkAtMostOneFailsafeAndNoMotionAfterIt
    Tether.LossAndDelayLaneChangeCompletes
    Tether.ThirtyPercentLossNoOldCommandReachesTheDriver
    Tether.DiscoveryUnderLossArmsOnlyWhenEverythingMatched)
foreach(_t ${_fault_tests})
  string(REGEX REPLACE "^Fault/([A-Za-z]+)\\.[A-Za-z]+/" "\\1_" _n "${_t}")
  string(REGEX REPLACE "^(Fault|Tether)\\." "" _n "${_n}")
  add_test(NAME fault_${_n} COMMAND test_fault --gtest_color=no --gtest_filter=${_t})
  # At 1x real time the figures are wall times: never beside another test.
  set_tests_properties(fault_${_n} PROPERTIES LABELS fault TIMEOUT 240 RUN_SERIAL TRUE
    ENVIRONMENT "TP_SOURCE_DIR=${PROJECT_SOURCE_DIR};TP_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()

# Two vehicles on one domain: a system test (label system), not only fault-tier.
tp_fault_test_exe(test_two_vehicles test_two_vehicles.cpp)
add_test(NAME test_two_vehicles COMMAND test_two_vehicles --gtest_color=no)
set_tests_properties(test_two_vehicles PROPERTIES LABELS system TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "TP_SOURCE_DIR=${PROJECT_SOURCE_DIR};TP_BUILD_DIR=${PROJECT_BINARY_DIR}")
