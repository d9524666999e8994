add_library(tp_sil sil_runner.cpp inprocess_stack.cpp)
target_include_directories(tp_sil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tp_sil PUBLIC tp_config tp_eval tp_plant_model tp_estimation tp_drive
                                    tp_guidance)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_package(CLI11 REQUIRED)
add_executable(tp-sil sil_main.cpp)
target_link_libraries(tp-sil PRIVATE tp_sil tp_cli)
