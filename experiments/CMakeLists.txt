# lcform_experiments: running scenarios and writing their outputs; the
# `lcform` program (run, validate, plot, list). The only layer that prints,
# parses command lines or draws.
# Subcommands with folders of their own (compare, tune) are globbed from them.
file(GLOB LCFORM_COMMAND_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/compare/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/tune/*.cpp)
add_library(lcform_experiments
  ${LCFORM_COMMAND_SOURCES}
  src/strategies.cpp
  src/plugins.cpp
  src/plugin_options.cpp
  src/data_files.cpp
  src/version.cpp
  src/simulate.cpp
  src/csv_writers.cpp
  src/summary_json.cpp
  src/provenance.cpp
  src/output_folder.cpp
  src/write_run.cpp
  src/commands.cpp
  src/animate_command.cpp
)
add_dependencies(lcform_experiments lcform_git_info)
target_include_directories(lcform_experiments PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${LCFORM_BUILD_INFO_DIR})
target_link_libraries(lcform_experiments
  PUBLIC lcform_tuning lcform_controllers lcform_planners lcform_collision lcform_core nlohmann_json::nlohmann_json
  # CLI11 parses the program's command lines only: no installed header names
  # it, so a plugin builds without it.
  PRIVATE CLI11::CLI11 lcform_stb lcform_warnings ${CMAKE_DL_LIBS})
# An installed library finds its data (figure scripts, example files) at this
# path from its own folder (data_files.cpp, cmake/lcformInstall.cmake).
file(RELATIVE_PATH lcform_lib_to_data /prefix/${CMAKE_INSTALL_LIBDIR} /prefix/${CMAKE_INSTALL_DATADIR}/lcform)
target_compile_definitions(lcform_experiments PRIVATE
  LCFORM_LIB_TO_DATA="${lcform_lib_to_data}"
  LCFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  LCFORM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  LCFORM_VERSION="${PROJECT_VERSION}"
  LCFORM_YAML_CPP_VERSION="${yaml-cpp_VERSION}")

add_executable(lcform src/main.cpp)
target_link_libraries(lcform PRIVATE lcform_experiments CLI11::CLI11 lcform_warnings)
# FCL and OMPL bind some 25 000 of their own symbols through the dynamic
# loader's global scope at every start, which it searches in load order:
# naming them first on the program's link line puts them at its front
# (`lcform --help` with them behind lcform's six libraries: 63.0 M
# instructions, 48.8 M static, 42.4 M so; benchmarks/README.md).
list(GET OMPL_LIBRARIES 0 lcform_libompl)
target_link_options(lcform PRIVATE "LINKER:--push-state,--no-as-needed" $<TARGET_FILE:fcl> ${lcform_libompl}
                    "LINKER:--pop-state")
set_target_properties(lcform PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# `lcform compare --mpi` (src/compare/mpi_runner.cpp): LCFORM_WITH_MPI is AUTO
# (built in when MPI's C bindings are found; Debian: libopenmpi-dev), ON (MPI
# required) or OFF (never; the sanitizer build).
set(LCFORM_WITH_MPI AUTO CACHE STRING "lcform compare --mpi: AUTO (when MPI is found), ON or OFF")
set_property(CACHE LCFORM_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
set(lcform_mpi OFF)
if(NOT LCFORM_WITH_MPI STREQUAL "OFF")
  # FindMPI looks for the C bindings only with C enabled (the project itself is C++).
  include(CheckLanguage)
  check_language(C)
  if(CMAKE_C_COMPILER)
    enable_language(C)
    find_package(MPI COMPONENTS C QUIET)
  endif()
  if(MPI_C_FOUND)
    set(lcform_mpi ON)
  elseif(LCFORM_WITH_MPI STREQUAL "ON")
    message(FATAL_ERROR "LCFORM_WITH_MPI is ON but no MPI was found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
endif()
if(lcform_mpi)
  target_link_libraries(lcform_experiments PRIVATE MPI::MPI_C)
  target_compile_definitions(lcform_experiments PUBLIC LCFORM_WITH_MPI=1)
endif()
message(STATUS "lcform compare --mpi: ${lcform_mpi} (LCFORM_WITH_MPI=${LCFORM_WITH_MPI})")

# The Python module `lcform` (experiments/python), on top of everything else.
add_subdirectory(python)
