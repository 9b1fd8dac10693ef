# lcform_collision: the FCL collision world of a scenario (shared by the
# safety monitor and the OMPL validity checker) and the safety monitor that
# measures every run. Kept apart from lcform_core so that core knows no FCL.
add_library(lcform_collision
  src/collision_world.cpp
  src/safety_monitor.cpp
)
target_include_directories(lcform_collision PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lcform_collision PUBLIC lcform_core PRIVATE fcl lcform_warnings)
