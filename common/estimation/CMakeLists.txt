file(GLOB TP_ESTIMATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tp_estimation ${TP_ESTIMATION_SOURCES})
target_include_directories(tp_estimation PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_estimation PUBLIC tp_vehicle tp_params tp_time Eigen3::Eigen)
