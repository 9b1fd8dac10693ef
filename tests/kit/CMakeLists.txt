# lcform_testing (lcform::testing): the conformance checks every strategy of
# a kind passes (include/lcform/testing/conformance.hpp), for the built-in
# strategies (tests/test_*_conformance.cpp) and for a plugin's own tests.
find_package(GTest REQUIRED)
add_library(lcform_testing src/conformance.cpp)
add_library(lcform::testing ALIAS lcform_testing)
target_include_directories(lcform_testing PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lcform_testing PUBLIC lcform_core GTest::gtest PRIVATE lcform_warnings)
