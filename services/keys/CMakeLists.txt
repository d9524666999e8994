find_package(CLI11 REQUIRED)
add_executable(tp-keys main.cpp)
target_link_libraries(tp-keys PRIVATE tp_security tp_cli CLI11::CLI11)
