add_library(tp_params params.cpp)
target_include_directories(tp_params PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_params PUBLIC yaml-cpp)
