# One GoogleTest executable per tests/test_*.cpp file.
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(kit)
file(GLOB LCFORM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)

# What every test program is compiled with (the precompiled header's target
# must match it flag for flag).
function(lcform_test_settings target)
  target_link_libraries(${target} PRIVATE lcform_experiments lcform_controllers lcform_planners lcform_collision lcform_core
                        lcform_testing GTest::gtest_main lcform_stb lcform_warnings)
  target_compile_definitions(${target} PRIVATE
    LCFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    LCFORM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # g++ 12 at -O3 reports false -Wstringop-overflow, -Wstringop-overread and
  # -Warray-bounds errors inside std::string's inlined operator+ and insert
  # (known g++ 12 false positives, of the kind of GCC bug 105329 in the
  # top-level CMakeLists.txt) in test files compiled with the precompiled
  # header, which inlines more. Real overflows in the tests are the sanitizer
  # build's to find (clang, AddressSanitizer); other compilers keep all three.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-stringop-overflow -Wno-stringop-overread -Wno-array-bounds)
  endif()
endfunction()

# One precompiled header shared by every test program: GoogleTest, Eigen and
# Ceres' Jet (through lcform/core/scalar.hpp), nlohmann::json and the standard
# headers the tests use, parsed once instead of once a test file: a third to
# a half of a test file's compile time in the clang sanitizer build
# (test_compare_run 8.5 -> 5.7 CPU s, test_conformance_kit 16.3 -> 9.1), a
# tenth under g++ -O3 (8 test files 58 -> 52 CPU s, plus 12 s for the
# header itself). Only headers of other projects and of the standard library:
# an edit of an lcform header rebuilds just the tests that include it.
# On in every build, whatever launcher compiles it: what is built never
# depends on what is installed (ccache caches these compilations too where its
# sloppiness allows precompiled headers, which quickstart.sh sets). OFF compiles
# each test file on its own (a check that every test includes what it uses).
option(LCFORM_TEST_PCH "Compile the tests with one shared precompiled header" ON)
if(LCFORM_TEST_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp CONTENT "// The precompiled header's own translation unit.\n")
  add_library(lcform_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp)
  lcform_test_settings(lcform_test_pch)
  target_precompile_headers(lcform_test_pch PRIVATE
    <gtest/gtest.h> <nlohmann/json.hpp> <Eigen/Dense> <ceres/jet.h>
    <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <filesystem> <fstream> <functional>
    <limits> <map> <memory> <optional> <random> <set> <span> <sstream> <string> <string_view> <thread> <variant> <vector>)
endif()

foreach(source ${LCFORM_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  lcform_test_settings(${name})
  if(LCFORM_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM lcform_test_pch)
  endif()
  # Label `figures`: the tests of the figures and animations, drawn by
  # matplotlib and ffmpeg (quickstart.sh runs them in the plain build's suite
  # only: under the sanitizers they would check nothing the others do not).
  set(labels "")
  if(name STREQUAL "test_figure_formats")
    set(labels figures)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS "${labels}")
endforeach()

# Where the kit's failures say they come from (tests/kit/CMakeLists.txt).
target_compile_definitions(test_conformance_kit PRIVATE LCFORM_KIT_INSTALLED_SOURCES="${LCFORM_KIT_INSTALLED_SOURCES}")

add_subdirectory(plugins)   # the plugins test_plugins loads
add_subdirectory(install)   # installs lcform and builds a plugin against the installed package

# libFuzzer targets (clang only; see tests/fuzz/CMakeLists.txt and `./quickstart.sh fuzz`).
if(LCFORM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# No tracked file names a path outside the repository.
add_test(NAME Repository.NamesNoPathOutsideIt COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/repo/names_no_outside_path.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(Repository.NamesNoPathOutsideIt PROPERTIES SKIP_RETURN_CODE 77)

# Every listing of a file in docs/ is the file (docs/extending.md shows the example in full).
add_test(NAME Repository.DocsListingsMatchTheirFiles
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/repo/docs_listings_match.py ${CMAKE_SOURCE_DIR})

# Every shipped scenario gives the trajectory hash recorded in
# tests/repo/results_recorded.json (a change that moves one on purpose records
# it anew: tests/repo/results_unchanged.py --record, and says why). The suites
# are checked by hand (--suites, minutes). Label `results`: the plain build only.
add_test(NAME Repository.ShippedScenariosGiveRecordedResults
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/repo/results_unchanged.py --lcform $<TARGET_FILE:lcform>)
set_tests_properties(Repository.ShippedScenariosGiveRecordedResults PROPERTIES LABELS results)

# The Python API's tests (tests/python, pytest), where the module is built
# (LCFORM_WITH_PYTHON; the sanitizer and fuzz builds leave it out).
if(TARGET _lcform)
  add_test(NAME python_api
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_api PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LCFORM_PROGRAM=$<TARGET_FILE:lcform>;PYTHONDONTWRITEBYTECODE=1;LCFORM_TRACKER_PLUGIN=$<TARGET_FILE:lcform_test_tracker_plugin>")
endif()

# The manual stays true: every shell block of README.md, docs/*.md and
# tests/README.md runs (tests/docs/run_doc_commands.py; the rule is in
# docs/development.md, "The doc test"), and every relative link and image of
# the Markdown files names something that exists. Label `docs`: quickstart.sh
# runs them in the plain build's suite only (the sanitizers would check
# nothing here that the other tests do not).
find_package(Python3 QUIET COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Docs.CommandsRun
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py
                   --source ${CMAKE_SOURCE_DIR} --build ${CMAKE_BINARY_DIR} --lcform $<TARGET_FILE:lcform>
                   --python ${Python3_EXECUTABLE} --jobs 2)
  set_tests_properties(Docs.CommandsRun PROPERTIES LABELS docs PROCESSORS 2 TIMEOUT 600)
  add_test(NAME Docs.LinksResolve
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py --links --source ${CMAKE_SOURCE_DIR})
  set_tests_properties(Docs.LinksResolve PROPERTIES LABELS docs)
endif()
