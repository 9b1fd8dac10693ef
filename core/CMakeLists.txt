# lcform_core: types, the unicycle and drive, the world, parameters and
# registries, the simulator, recording and scenario loading. Knows no
# strategy by name. (Collision geometry with FCL will be its own target here.)
add_library(lcform_core
  src/world.cpp
  src/polygon.cpp
  src/occupancy_map.cpp
  src/occupancy_map_reader.cpp
  src/motion.cpp
  src/scenario.cpp
  src/params.cpp
  src/names.cpp
  src/scenario_error.cpp
  src/yaml_reader.cpp
  src/overrides.cpp
  src/scenario_loader.cpp
  src/strategy_reader.cpp
  src/formation_graph.cpp
  src/formation_schedule_reader.cpp
  src/scenario_checks.cpp
  src/scenario_writer.cpp
  src/simulator.cpp
  src/formation_schedule.cpp
  src/simulator_world.cpp
  src/simulator_schedule.cpp
  src/fault_model.cpp
  src/recorder.cpp
  src/trajectory_hash.cpp
  src/run_summary.cpp
  src/string_stability.cpp
  src/scenario_family.cpp
  src/reachability.cpp
)
target_include_directories(lcform_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<BUILD_INTERFACE:${LCFORM_GENERATED_INCLUDE_DIR}>)
target_link_libraries(lcform_core PUBLIC Eigen3::Eigen yaml-cpp PRIVATE lcform_stb lcform_warnings)
add_subdirectory(collision)
