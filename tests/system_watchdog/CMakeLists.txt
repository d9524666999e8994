# Readiness and the systemd watchdog of the vehicle services (sd_notify), with the test playing
# the service manager: READY=1, WATCHDOG=1 from the loop, none while SIGSTOPped, STOPPING=1.
add_test(NAME test_watchdog
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_watchdog.py ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(test_watchdog PROPERTIES LABELS system TIMEOUT 120)
