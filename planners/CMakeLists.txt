# lcform_planners: reference generators for the leader (limit cycle, potential
# field, OMPL paths, analytic curves). OMPL stays private (only the .cpp sees
# it); the collision world is public so that users of the planners get FCL's world.
add_library(lcform_planners
  src/analytic_references.cpp
  src/covering_discs.cpp
  src/cluster_cycles.cpp
  src/limit_cycle_generator.cpp
  src/ompl_path_generator.cpp
  src/potential_field_generator.cpp
  src/register.cpp
  src/rounded_path.cpp
)
target_include_directories(lcform_planners PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lcform_planners PUBLIC lcform_core lcform_collision PRIVATE lcform_ompl lcform_warnings)
