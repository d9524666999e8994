# Baseline path trackers (pure pursuit, Stanley, LOS + kinematic law) for the comparison in
# sim/bench. Plain C++, no DDS.
add_library(tp_baselines track_command.cpp pure_pursuit.cpp stanley.cpp los_kinematic.cpp)
target_include_directories(tp_baselines PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_baselines PUBLIC tp_guidance tp_vehicle tp_params)
