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

# Installed with the package (cmake/lcformInstall.cmake exports the set):
# find_package(lcform) gives lcform::testing.
install(TARGETS lcform_testing EXPORT lcformTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
