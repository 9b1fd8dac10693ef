# One GoogleTest executable per tests/test_*.cpp file.
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(kit)
file(GLOB LCFORM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${LCFORM_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE lcform_experiments lcform_controllers lcform_planners lcform_collision lcform_core
                        lcform_testing GTest::gtest_main lcform_stb lcform_warnings)
  target_compile_definitions(${name} PRIVATE
    LCFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    LCFORM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

add_subdirectory(plugins)   # the plugins test_plugins loads
add_subdirectory(install)   # installs lcform and builds a plugin against the installed package

# libFuzzer targets (clang only; see tests/fuzz/CMakeLists.txt and `./quickstart.sh fuzz`).
if(LCFORM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# No tracked file names a path outside the repository.
add_test(NAME Repository.NamesNoPathOutsideIt COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/repo/names_no_outside_path.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(Repository.NamesNoPathOutsideIt PROPERTIES SKIP_RETURN_CODE 77)

# The Python API's tests (tests/python, pytest), where the module is built
# (LCFORM_WITH_PYTHON; the sanitizer and fuzz builds leave it out).
if(TARGET _lcform)
  add_test(NAME python_api
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_api PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LCFORM_PROGRAM=$<TARGET_FILE:lcform>;PYTHONDONTWRITEBYTECODE=1;LCFORM_TRACKER_PLUGIN=$<TARGET_FILE:lcform_test_tracker_plugin>")
endif()
