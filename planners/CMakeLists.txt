# lcform_planners: reference generators for the leader (limit cycle, analytic curves).
add_library(lcform_planners
  src/analytic_references.cpp
  src/limit_cycle_generator.cpp
  src/register.cpp
  src/rounded_path.cpp
)
target_include_directories(lcform_planners PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lcform_planners PUBLIC lcform_core PRIVATE lcform_warnings)
