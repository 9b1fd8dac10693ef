# An lcform plugin project outside lcform: it knows lcform only through the
# installed CMake package (configure with -DCMAKE_PREFIX_PATH=<lcform's prefix>).
# Builds the plugin libexternal_strategy.so (a reference generator and a
# formation law, docs/extending.md) and its tests, which check the plugin
# file with lcform's conformance kit (lcform::testing).
cmake_minimum_required(VERSION 3.16)
project(external_strategy LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lcform 0.1.0 CONFIG REQUIRED)   # exactly the version that will load the plugin
message(STATUS "lcform ${lcform_VERSION} from ${lcform_DIR}")

# MODULE: a library loaded at run time (`lcform run --plugin`), never linked.
add_library(external_strategy MODULE plugin.cpp vortex_field.cpp)
target_link_libraries(external_strategy PRIVATE lcform::controllers lcform::core)
# Warnings; errors only where the builder asks (-DCMAKE_COMPILE_WARNING_AS_ERROR=ON, as lcform's CI does).
target_compile_options(external_strategy PRIVATE -Wall -Wextra)

# The plugin's own tests: the built file through lcform's conformance kit.
enable_testing()
add_executable(test_external_strategy test_external_strategy.cpp)
target_link_libraries(test_external_strategy PRIVATE lcform::testing GTest::gtest_main)
target_compile_definitions(test_external_strategy PRIVATE
  EXTERNAL_PLUGIN="$<TARGET_FILE:external_strategy>"
  EXTERNAL_TUNING_FILE="${CMAKE_CURRENT_SOURCE_DIR}/tuning.yaml")
add_dependencies(test_external_strategy external_strategy)
add_test(NAME external_strategy COMMAND test_external_strategy)
