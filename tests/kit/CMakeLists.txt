# lcform_testing (lcform::testing): the conformance checks every strategy of
# a kind passes (include/lcform/testing/conformance.hpp), for the built-in
# strategies (tests/test_*_conformance.cpp) and for a plugin's own tests,
# which load the plugin file and check its strategies and the tuner's exact
# derivatives through them (include/lcform/testing/plugin_checks.hpp).
#
# Static, unlike lcform's other libraries: GoogleTest (Debian's libgtest.a,
# static) must exist once in a test program. A shared kit would carry a copy
# of its own, which agrees with the program's only as long as the dynamic
# loader happens to bind both to one (test_conformance_kit checks that the
# kit's failures reach the program's test runner).
find_package(GTest REQUIRED)
add_library(lcform_testing STATIC src/conformance.cpp src/plugin_checks.cpp)
add_library(lcform::testing ALIAS lcform_testing)
set_target_properties(lcform_testing PROPERTIES EXPORT_NAME testing POSITION_INDEPENDENT_CODE ON)
target_include_directories(lcform_testing PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lcform_testing PUBLIC lcform_experiments lcform_tuning lcform_core GTest::gtest
                      PRIVATE $<BUILD_INTERFACE:lcform_warnings>)

# A failure GoogleTest reports names the file of the check (__FILE__): the
# kit's sources are installed (below) and compiled as if they were there, so
# that the file a plugin author's failure names exists on their machine,
# relative to lcform's install prefix (share/lcform/testing/conformance.cpp),
# not in lcform's source tree. Each check's message also names the section
# of docs/extending.md that explains it (installed as share/lcform/docs/).
# tests/test_conformance_kit.cpp checks both.
set(LCFORM_KIT_INSTALLED_SOURCES ${CMAKE_INSTALL_DATADIR}/lcform/testing)
set(LCFORM_KIT_INSTALLED_SOURCES ${LCFORM_KIT_INSTALLED_SOURCES} PARENT_SCOPE)
# Both spellings of the source folder: the absolute one CMake gives the
# compiler, and the one relative to the build folder that ccache's base_dir
# hands it instead.
file(RELATIVE_PATH kit_sources_from_build ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(lcform_testing PRIVATE
                       "-ffile-prefix-map=${CMAKE_CURRENT_SOURCE_DIR}/src=${LCFORM_KIT_INSTALLED_SOURCES}"
                       "-ffile-prefix-map=${kit_sources_from_build}=${LCFORM_KIT_INSTALLED_SOURCES}")

# Installed with the package (cmake/lcformInstall.cmake exports the set):
# find_package(lcform) gives lcform::testing.
install(TARGETS lcform_testing EXPORT lcformTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES src/conformance.cpp src/plugin_checks.cpp DESTINATION ${LCFORM_KIT_INSTALLED_SOURCES})
