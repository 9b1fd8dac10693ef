# The installed package, tested from outside: install this build tree into a
# temporary prefix, build tests/install/external_plugin/ against it (only
# find_package(lcform)), load its plugin into the installed `lcform` and run
# a scenario with its strategy; then build the example project as installed
# (share/lcform/examples/external_strategy, checked against the source
# tree's examples/external_strategy) against it and run its kit tests, its
# scenario, suite and tuning file through the installed `lcform` (install_test.cmake). Label `install`: it builds two
# small projects of its own; skip it with `ctest -LE install`.
add_test(NAME PackageInstall.ExternalPluginRuns
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DPROJECT_TEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/external_plugin
                 -DEXAMPLE_DIR=${CMAKE_SOURCE_DIR}/examples/external_strategy
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DWARNINGS_AS_ERRORS=${LCFORM_WERROR}
                 "-DPYTHON=$<$<TARGET_EXISTS:_lcform>:${Python3_EXECUTABLE}>"
                 "-DPYTHON_PACKAGE_DIR=${LCFORM_PYTHON_INSTALL_DIR}"
                 -DREFERENCE_HASHES=${CMAKE_CURRENT_SOURCE_DIR}/../reference_hashes.hpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(PackageInstall.ExternalPluginRuns PROPERTIES LABELS install TIMEOUT 600)
