# lcform_tuning: gain tuning over simulated runs (Ceres and NLopt backends).
file(GLOB LCFORM_TUNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(lcform_tuning ${LCFORM_TUNING_SOURCES})
target_include_directories(lcform_tuning PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lcform_tuning PUBLIC lcform_controllers lcform_planners lcform_collision lcform_core Ceres::ceres NLopt::nlopt_cxx
                      PRIVATE lcform_warnings)
