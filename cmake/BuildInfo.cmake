# Provenance for summary.json: the lcform commit is read at build time (not
# only at configure time) by a small script that rewrites the generated
# header only when the commit changes, so rebuilding stays incremental.
set(LCFORM_BUILD_INFO_DIR ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${LCFORM_BUILD_INFO_DIR}/lcform)
add_custom_target(lcform_git_info ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${LCFORM_BUILD_INFO_DIR}/lcform/git_info.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/WriteGitInfo.cmake
  BYPRODUCTS ${LCFORM_BUILD_INFO_DIR}/lcform/git_info.hpp
  COMMENT "lcform commit for provenance")
