# The operating region alone (params only), so motor_io can enforce it without guidance.
add_library(tp_region region.cpp)
target_include_directories(tp_region PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_region PUBLIC tp_params)

add_library(tp_guidance mission.cpp mission_yaml.cpp path.cpp los.cpp executor.cpp)
target_include_directories(tp_guidance PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_guidance PUBLIC tp_params tp_region PRIVATE yaml-cpp)
# Mission CSV reader and the pre-upload feasibility checks (which use the vehicle/soil model).
target_sources(tp_guidance PRIVATE mission_csv.cpp feasibility.cpp)
target_link_libraries(tp_guidance PUBLIC tp_vehicle)
