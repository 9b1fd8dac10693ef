# The Python module `lcform` (issue 14): pybind11 bindings of the commands'
# library functions (run, validate, compare, tune, the strategy registry) and
# the pure-Python package around them. Built into <build>/python/lcform, so
# that `PYTHONPATH=build/python python3 -c "import lcform"` works, and
# installed by `cmake --install` into the interpreter's package folder.
# Debian's interpreter is /usr/bin/python3 (the first python3 on PATH may be
# another one without numpy): it is the default when present.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the lcform module is built for")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
set(lcform_python_found OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(lcform_python_found ON)
endif()
option(LCFORM_WITH_PYTHON "Build the Python module lcform (needs pybind11-dev and python3-dev)" ${lcform_python_found})
if(NOT LCFORM_WITH_PYTHON)
  return()
endif()
if(NOT lcform_python_found)
  message(FATAL_ERROR "LCFORM_WITH_PYTHON is ON but pybind11 (pybind11-dev) or Python 3 (python3-dev) was not found")
endif()

# The module is a shared object: every library it links must be position
# independent (they are shared libraries by default; also when built static).
foreach(lib lcform_core lcform_collision lcform_controllers lcform_planners lcform_tuning lcform_experiments)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

set(LCFORM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/lcform)
pybind11_add_module(_lcform NO_EXTRAS  # no LTO: builds faster, the bindings are not the hot path
  src/module.cpp
  src/errors.cpp
  src/run_binding.cpp
  src/strategy_binding.cpp
  src/strategy_options.cpp
  src/compare_binding.cpp
  src/tune_binding.cpp
)
target_include_directories(_lcform PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(_lcform PRIVATE lcform_experiments lcform_warnings)
set_target_properties(_lcform PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LCFORM_PYTHON_DIR})

# The pure-Python files beside the module, copied on every build.
file(GLOB LCFORM_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcform/*.py)
set(lcform_python_copies)
foreach(file ${LCFORM_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${LCFORM_PYTHON_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${LCFORM_PYTHON_DIR}/${name}
                     DEPENDS ${file} COMMENT "lcform python: ${name}")
  list(APPEND lcform_python_copies ${LCFORM_PYTHON_DIR}/${name})
endforeach()
add_custom_target(lcform_python ALL DEPENDS ${lcform_python_copies} _lcform)

# `cmake --install`: into the interpreter's package folder under the install
# prefix: lib/python3.X/dist-packages for Debian's /usr/bin/python3 (with the
# default prefix /usr/local: /usr/local/lib/python3.11/dist-packages, on its
# sys.path; not dpkg's /usr/lib/python3/dist-packages), lib/python3.X/site-packages
# for other interpreters (a virtual environment's, with --prefix the
# environment). Relative to the prefix, so `cmake --install --prefix P` keeps
# everything under P. LCFORM_PYTHON_INSTALL_DIR chooses another folder.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
                "import os, sysconfig; p = sysconfig.get_path('platlib'); print(os.path.basename(os.path.dirname(p)) + '/' + os.path.basename(p))"
                OUTPUT_VARIABLE lcform_python_tail OUTPUT_STRIP_TRAILING_WHITESPACE)
set(LCFORM_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/${lcform_python_tail}" CACHE PATH
    "Where cmake --install puts the lcform Python package (relative: under the install prefix)")
if(IS_ABSOLUTE "${LCFORM_PYTHON_INSTALL_DIR}")
  set(lcform_python_dest "${LCFORM_PYTHON_INSTALL_DIR}/lcform")
  file(RELATIVE_PATH lcform_python_to_lib "${lcform_python_dest}" "${CMAKE_INSTALL_FULL_LIBDIR}")
else()
  set(lcform_python_dest "${LCFORM_PYTHON_INSTALL_DIR}/lcform")
  file(RELATIVE_PATH lcform_python_to_lib "/prefix/${lcform_python_dest}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
endif()
# The installed module finds lcform's shared libraries from where it lies, whatever the prefix.
set_target_properties(_lcform PROPERTIES INSTALL_RPATH "$ORIGIN/${lcform_python_to_lib}")
install(TARGETS _lcform LIBRARY DESTINATION ${lcform_python_dest} COMPONENT python)
install(FILES ${LCFORM_PYTHON_FILES} DESTINATION ${lcform_python_dest} COMPONENT python)
