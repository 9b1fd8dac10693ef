# `cmake --install BUILD --prefix P`: lcform's libraries, headers, the
# `lcform` program, its figure scripts and example files, and a CMake package
# (find_package(lcform CONFIG) gives lcform::core, lcform::collision,
# lcform::controllers, lcform::planners, lcform::tuning, lcform::experiments,
# lcform::ompl, and lcform::testing, the conformance kit, installed by
# tests/kit/CMakeLists.txt into the same export set). Layout under P:
#   bin/lcform
#   lib/liblcform_*.so.<version> (SONAME: the exact version, see below) and liblcform_*.so
#   include/lcform/...                      every library's public headers and lcform/core/version.hpp
#   share/lcform/{plot,scenarios,suites,tuning,maps}   found by an installed lcform from where its
#                                           library is (experiments/src/data_files.cpp)
#   share/lcform/examples/external_strategy/   the plugin example project (docs/extending.md), which
#                                           the install test builds from there
#   share/lcform/docs/                      the user documentation (docs/*.md and its figures),
#                                           which the conformance kit's messages name
#   share/lcform/testing/                   the conformance kit's sources, the files its failures
#                                           name (tests/kit/CMakeLists.txt)
#   lib/cmake/lcform/                       lcformConfig.cmake, its version file, the exported targets
include(CMakePackageConfigHelpers)

set(LCFORM_LIBRARIES lcform_core lcform_collision lcform_controllers lcform_planners lcform_tuning lcform_experiments)
set(LCFORM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lcform)

# Relative paths between the install folders, valid whatever prefix `cmake
# --install --prefix` is given: the program finds its libraries through
# $ORIGIN, the libraries each other in their own folder.
file(RELATIVE_PATH lcform_bin_to_lib /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_LIBDIR})
foreach(lib ${LCFORM_LIBRARIES})
  string(REPLACE "lcform_" "" export_name ${lib})
  # lcform makes no ABI promise between versions (a plugin's tag must name the
  # same version, lcform/core/abi.hpp): the SONAME is the whole version.
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${export_name} VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION} INSTALL_RPATH "$ORIGIN")
endforeach()
set_target_properties(lcform PROPERTIES INSTALL_RPATH "$ORIGIN/${lcform_bin_to_lib}")

install(TARGETS ${LCFORM_LIBRARIES} EXPORT lcformTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lcform RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Debian's libstb (occupancy maps), linked privately by core and experiments:
# exported as lcform::stb so that a static build's exported targets can name
# it (a shared library's private dependency is not exported at all).
set_target_properties(lcform_stb PROPERTIES EXPORT_NAME stb)
install(TARGETS lcform_stb EXPORT lcformTargets)

foreach(dir core/include core/collision/include controllers/include planners/include tuning/include
            experiments/include ${LCFORM_GENERATED_INCLUDE_DIR})
  if(NOT IS_ABSOLUTE ${dir})
    set(dir ${CMAKE_SOURCE_DIR}/${dir})
  endif()
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
endforeach()

# The figure scripts and, beside them, their library lcform_plot/ (a script
# run by path finds the package in its own folder).
install(DIRECTORY experiments/plot/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lcform/plot
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY experiments/scenarios experiments/suites experiments/tuning experiments/maps
        DESTINATION ${CMAKE_INSTALL_DATADIR}/lcform
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.md" PATTERN "*.pgm" PATTERN "*.png" PATTERN "*.py")

# The example plugin project, as a user copies it (without a build folder
# or run outputs that a build in the source tree may have left).
install(DIRECTORY examples/external_strategy DESTINATION ${CMAKE_INSTALL_DATADIR}/lcform/examples
        PATTERN "build" EXCLUDE PATTERN "out" EXCLUDE)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lcform/docs
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png" PATTERN "*.svg" PATTERN "*.gif")

install(EXPORT lcformTargets NAMESPACE lcform:: DESTINATION ${LCFORM_CMAKE_DIR})
configure_package_config_file(cmake/lcformConfig.cmake.in ${CMAKE_BINARY_DIR}/lcformConfig.cmake
                              INSTALL_DESTINATION ${LCFORM_CMAKE_DIR})
# Plugins must be built against the very version that loads them (their ABI
# tag names it), so the version file accepts only that version.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/lcformConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/lcformConfig.cmake ${CMAKE_BINARY_DIR}/lcformConfigVersion.cmake
              cmake/lcformOmplTarget.cmake
        DESTINATION ${LCFORM_CMAKE_DIR})
