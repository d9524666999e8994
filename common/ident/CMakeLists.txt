# Identification of the net-force vs slip curve (Fig. 11) from straight runs: no DDS.
add_library(tp_ident slip_fit.cpp straight_run.cpp)
target_include_directories(tp_ident PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_ident PUBLIC tp_vehicle PRIVATE tp_control)
