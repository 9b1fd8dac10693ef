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

# lcform's version for the public headers (lcform/core/version.hpp, installed
# with them): a plugin's ABI tag (lcform/core/abi.hpp) names the version it
# was compiled against.
set(LCFORM_GENERATED_INCLUDE_DIR ${CMAKE_BINARY_DIR}/include)
configure_file(${CMAKE_SOURCE_DIR}/cmake/version.hpp.in ${LCFORM_GENERATED_INCLUDE_DIR}/lcform/core/version.hpp @ONLY)
