add_library(tp_time clock.cpp)
target_include_directories(tp_time PUBLIC ${PROJECT_SOURCE_DIR}/common)
find_package(Threads REQUIRED)
target_link_libraries(tp_time PUBLIC Threads::Threads)
