# OMPL 1.5.2 (Debian 12) has a config file but no imported target: this makes
# one, an INTERFACE target NAME, from the variables its config sets. Used by
# the build (lcform_ompl) and by the installed package (lcform::ompl, see
# lcformConfig.cmake.in), so that both make it the same way.
# Call after find_package(ompl) and find_package(Boost COMPONENTS serialization filesystem system).
function(lcform_add_ompl_target name)
  if(TARGET ${name})
    return()
  endif()
  if("IMPORTED" IN_LIST ARGN)
    add_library(${name} INTERFACE IMPORTED)
  else()
    add_library(${name} INTERFACE)
  endif()
  # OMPL_INCLUDE_DIRS also holds /usr/include, which breaks -isystem ordering: use OMPL_INCLUDE_DIR.
  target_include_directories(${name} SYSTEM INTERFACE ${OMPL_INCLUDE_DIR})
  target_link_libraries(${name} INTERFACE ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system)
endfunction()
