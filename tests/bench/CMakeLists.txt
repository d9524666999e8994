# Benchmarks: programs that print figures (never timed tests). Built with the project, run by hand
# or by the results command.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# What a benchmark measures in its own code is measured at the project's -O2, not the tests' -O1.
add_compile_options($<$<CONFIG:RelWithDebInfo,Release>:-O2>)
find_package(CLI11 REQUIRED)
if(TARGET tp_vision AND TARGET tp_camera_sim AND TARGET tp_bus)
  add_executable(bench_vision bench_vision.cpp)
  target_compile_definitions(bench_vision PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_vision PRIVATE tp_bus tp_vision tp_camera_sim tp_cli)
endif()
# End-to-end vision latency (frame capture -> fused state): starts the real vision stack.
if(TARGET tp-vision AND TARGET tp-camera-sim AND TARGET tp_bus)
  add_executable(bench_vision_latency bench_vision_latency.cpp)
  target_compile_definitions(bench_vision_latency PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          TP_BUILD_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(bench_vision_latency PRIVATE tp_systest tp_bus tp_cli)
  add_dependencies(bench_vision_latency tp-plant tp-motor-io tp-fusion tp-guidance tp-control
                   tp-station tp-camera-sim tp-vision)
endif()
# System benchmarks: bus chain latency, control-loop jitter, simulation speed, memory/CPU
# and start-up of the multi-process stack. Each takes --out FILE.md; a smoke test runs each briefly.
if(TARGET tp_bus AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_bus_chain.cpp)
  add_executable(bench_bus_chain bench_bus_chain.cpp)
  target_compile_definitions(bench_bus_chain PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_bus_chain PRIVATE tp_systest tp_bus tp_security tp_cli)
endif()
# The cost of DDS Security's AES-GCM-GMAC per sample size (the sign-or-encrypt figure).
if(TARGET tp_security AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_crypto.cpp)
  find_package(OpenSSL 3 REQUIRED)
  add_executable(bench_crypto bench_crypto.cpp)
  target_link_libraries(bench_crypto PRIVATE OpenSSL::Crypto tp_cli)
endif()
if(TARGET tp_bus AND TARGET tp_config AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_loop_jitter.cpp)
  add_executable(bench_loop_jitter bench_loop_jitter.cpp)
  target_compile_definitions(bench_loop_jitter PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_loop_jitter PRIVATE tp_systest tp_bus tp_config tp_cli)
endif()
if(TARGET tp_bus AND TARGET tp_sil AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_system.cpp)
  add_executable(bench_system bench_system.cpp)
  target_compile_definitions(bench_system PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_system PRIVATE tp_systest tp_bus tp_sil tp_cli)
endif()
# Soak: the multi-process stack flying missions back to back for hours of bus time.
if(TARGET tp_bus AND TARGET tp_guidance AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_soak.cpp)
  add_executable(bench_soak bench_soak.cpp)
  target_compile_definitions(bench_soak PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_soak PRIVATE tp_systest tp_bus tp_guidance tp_cli)
  foreach(_svc tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station)
    if(TARGET ${_svc})
      add_dependencies(bench_soak ${_svc})
    endif()
  endforeach()
endif()
# DDS Security across the tether (two network namespaces; root): discovery and CPU, plain vs
# secured. No smoke test: it needs root and about 5 minutes; deploy/results.sh runs it.
if(TARGET tp_systest_netns AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_security.cpp)
  find_package(nlohmann_json REQUIRED)
  add_executable(bench_security bench_security.cpp)
  target_compile_definitions(bench_security PRIVATE TP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_security PRIVATE tp_systest_netns tp_cli nlohmann_json::nlohmann_json)
  foreach(_svc tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station tp-keys)
    if(TARGET ${_svc})
      add_dependencies(bench_security ${_svc})
    endif()
  endforeach()
endif()
# Smoke tests (label bench): each system benchmark in a very short mode; they fail when a program
# fails or prints a figure that is not finite. Not timed: the figures are not checked.
if(TARGET bench_system)
  foreach(_svc tp-plant tp-motor-io tp-fusion tp-guidance tp-control tp-station)
    if(TARGET ${_svc})
      add_dependencies(bench_system ${_svc})
    endif()
  endforeach()
endif()
set(_tp_bench_not_finite "(^|[ \t])-?(nan|inf)([ \t]|$)")
if(TARGET bench_bus_chain)
  add_test(NAME bench_bus_chain_smoke
           COMMAND bench_bus_chain --samples 20 --warmup 10 --gap-us 0 --out
                   ${CMAKE_CURRENT_BINARY_DIR}/bench_bus_chain_smoke.md)
  set_tests_properties(bench_bus_chain_smoke PROPERTIES LABELS bench TIMEOUT 60
                       FAIL_REGULAR_EXPRESSION "${_tp_bench_not_finite}")
endif()
if(TARGET bench_crypto)
  add_test(NAME bench_crypto_smoke
           COMMAND bench_crypto --seconds 0.02 --out ${CMAKE_CURRENT_BINARY_DIR}/bench_crypto_smoke.md)
  set_tests_properties(bench_crypto_smoke PROPERTIES LABELS bench TIMEOUT 60
                       FAIL_REGULAR_EXPRESSION "${_tp_bench_not_finite}")
endif()
if(TARGET bench_loop_jitter)
  add_test(NAME bench_loop_jitter_smoke
           COMMAND bench_loop_jitter --seconds 0.5 --out
                   ${CMAKE_CURRENT_BINARY_DIR}/bench_loop_jitter_smoke.md)
  set_tests_properties(bench_loop_jitter_smoke PROPERTIES LABELS bench TIMEOUT 30
                       FAIL_REGULAR_EXPRESSION "${_tp_bench_not_finite}")
endif()
if(TARGET bench_system)
  add_test(NAME bench_system_smoke
           COMMAND bench_system --mission ${PROJECT_SOURCE_DIR}/deploy/missions/lane_change_0p1.yaml
                   --only sil,resources,startup --resource-rtf 2 --resource-window 1
                   --startup-reps 1
                   --sil-repeats 1 --out ${CMAKE_CURRENT_BINARY_DIR}/bench_system_smoke.md)
  set_tests_properties(bench_system_smoke PROPERTIES LABELS bench TIMEOUT 180 RUN_SERIAL TRUE
                       FAIL_REGULAR_EXPRESSION "${_tp_bench_not_finite}")
endif()
if(TARGET bench_soak)
  # Two legs (a mission and its transit); the RSS bound is loose: two missions measure no leak.
  add_test(NAME bench_soak_smoke
           COMMAND bench_soak --duration-s 1 --min-missions 2 --rtf 10 --max-rss-growth-pct 50
                   --out ${CMAKE_CURRENT_BINARY_DIR}/bench_soak_smoke.md)
  set_tests_properties(bench_soak_smoke PROPERTIES LABELS bench TIMEOUT 300 RUN_SERIAL TRUE
                       FAIL_REGULAR_EXPRESSION "${_tp_bench_not_finite}")
endif()
