file(GLOB TP_VEHICLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tp_vehicle ${TP_VEHICLE_SOURCES})
target_include_directories(tp_vehicle PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_vehicle PUBLIC tp_params Eigen3::Eigen)
