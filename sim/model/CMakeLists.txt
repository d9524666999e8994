# The simulated plant: soft-soil tracked vehicle, motors, sensors, open-loop schedules. No DDS.
add_library(tp_plant_model plant_params.cpp plant.cpp sensors.cpp open_loop.cpp plant_config.cpp)
target_include_directories(tp_plant_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tp_plant_model PUBLIC tp_vehicle tp_params tp_time yaml-cpp
                                     PRIVATE Eigen3::Eigen)
