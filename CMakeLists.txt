cmake_minimum_required(VERSION 3.25)
project(lcform VERSION 0.1.0 DESCRIPTION "Formation control and obstacle avoidance of nonholonomic robots" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LCFORM_BUILD_TESTS "Build the test suite" ON)
option(LCFORM_BUILD_BENCHMARKS "Build the Google Benchmark benchmarks" ON)
option(LCFORM_BUILD_FUZZERS "Build the libFuzzer targets (clang only, see quickstart.sh fuzz)" OFF)
# Warnings are errors only where the project asks for it: .ci/run turns this on
# (LCFORM_WERROR=1 ./quickstart.sh test), so CI fails on a warning of g++ 12 or
# clang 14, while a user's build with another compiler still builds.
option(LCFORM_WERROR "Treat warnings in lcform's own code as errors (CI)" OFF)

# lcform's libraries are shared, each with the SONAME of its exact version: a
# plugin (a shared library loaded by `lcform --plugin`) links against the same
# copies of the registry, the scenario types and the laws as the program that
# loads it, not copies of its own (cmake/lcformInstall.cmake, docs/extending.md).
set(BUILD_SHARED_LIBS ON)
# In a shared library g++ assumes that any exported function may be replaced
# at load time, so it will not inline one into a caller in the same library,
# and the linker routes such calls through the dynamic loader. Nothing of
# lcform is meant to be replaced: calls within a library bind within it, as
# in a static build (benchmarks/README.md, "Shared libraries and plugins").
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
add_link_options($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,SHARED_LIBRARY>:LINKER:-Bsymbolic-functions>)
include(GNUInstallDirs)

# Every dependency comes from Debian 12's packages (see README.md, quick start).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fcl REQUIRED)                       # target: fcl
find_package(Ceres REQUIRED)                     # target: Ceres::ceres
find_package(NLopt CONFIG REQUIRED               # the C++ config gives NLopt::nlopt_cxx
  PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
find_package(ompl REQUIRED)                      # 1.5.2 has no imported target: make one
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
include(cmake/lcformOmplTarget.cmake)
lcform_add_ompl_target(lcform_ompl)

# Debian's libstb (stb_image, stb_image_write): occupancy-map images, map.png.
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
if(NOT TARGET lcform_stb)
  add_library(lcform_stb INTERFACE)
  target_include_directories(lcform_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
  target_link_libraries(lcform_stb INTERFACE ${STB_LIBRARY})
endif()

# Warnings for lcform's own code only (not for third-party headers).
add_library(lcform_warnings INTERFACE)
target_compile_options(lcform_warnings INTERFACE -Wall -Wextra $<$<BOOL:${LCFORM_WERROR}>:-Werror>)
# g++ 12 at -O3 reports false -Wrestrict errors inside std::string's operator+
# (GCC bug 105329, fixed in 13); the warning stays on for every other compiler.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(lcform_warnings INTERFACE -Wno-restrict)
endif()

include(cmake/BuildInfo.cmake)

add_subdirectory(core)
add_subdirectory(controllers)
add_subdirectory(planners)
add_subdirectory(tuning)
add_subdirectory(experiments)

include(cmake/lcformInstall.cmake)

if(LCFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LCFORM_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
