# A plugin project outside lcform: it knows lcform only through its installed
# CMake package (CMAKE_PREFIX_PATH=<prefix>). Used by tests/install/install_test.cmake.
cmake_minimum_required(VERSION 3.16)
project(damped_kanayama_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lcform 0.1.0 CONFIG REQUIRED)
message(STATUS "lcform ${lcform_VERSION} from ${lcform_DIR}")

# MODULE: a library to be loaded at run time (`lcform run --plugin`), not linked.
add_library(damped_kanayama MODULE damped_kanayama.cpp)
target_link_libraries(damped_kanayama PRIVATE lcform::controllers lcform::core)
# Warnings; errors only where the builder asks (-DCMAKE_COMPILE_WARNING_AS_ERROR=ON, as lcform's CI does).
target_compile_options(damped_kanayama PRIVATE -Wall -Wextra)
