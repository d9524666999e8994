add_library(tp_eval run_eval.cpp)
target_include_directories(tp_eval PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_eval PUBLIC tp_guidance tp_plot)
