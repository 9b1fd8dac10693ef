# cmake -DBUILD_DIR=... -DPROJECT_TEMPLATE=... -DEXAMPLE_DIR=... -DCXX_COMPILER=... [-DCXX_COMPILER_LAUNCHER=...]
#       [-DCXX_FLAGS=...] [-DBUILD_TYPE=...] [-DPYTHON=... -DPYTHON_PACKAGE_DIR=... -DREFERENCE_HASHES=...]
#       -P install_test.cmake
# Installs the build tree BUILD_DIR into a temporary prefix, builds the plugin
# project PROJECT_TEMPLATE (a copy, so that nothing in it can point back into
# the source tree) against the installed package, and checks with the
# installed `lcform`: every installed example file validates; --version
# names the installed data folder; list shows
# the plugin's strategy; a run with the plugin's tracker (the paper's gains,
# k3 from zeta = 1) reaches the target, draws its figures with the installed
# scripts, and equals the run of the installed paper.yaml bit for bit
# (trajectory hash); the file's `plugins:` is refused without permission.
# Then the example project as installed (share/lcform/examples/external_strategy,
# which must hold every file of the source tree's EXAMPLE_DIR, identical),
# copied out of the prefix as a user would: it builds against the installed
# package, its own tests pass (the
# plugin file through the installed conformance kit lcform::testing, and the
# tuner's exact gradient through its law against central differences); the
# installed `lcform` lists its strategies, runs its scenario to the target,
# compares its generator with the built-in ones in its suite (one seed per
# family) and tunes its law's gains with exact derivatives.
# The temporary folder is removed when every check passed, kept otherwise.
cmake_minimum_required(VERSION 3.25)

if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(tmp "$ENV{TMPDIR}")
else()
  set(tmp /tmp)
endif()
string(RANDOM LENGTH 10 suffix)
set(root "${tmp}/lcform-install-test-${suffix}")
file(MAKE_DIRECTORY "${root}")
set(prefix "${root}/prefix")
set(project "${root}/project")
set(example "${root}/example")
set(lcform "${prefix}/bin/lcform")

# Runs a command; fails the test unless it exits with EXPECT (default 0).
# Its output is left in OUT_VAR / ERR_VAR of the caller.
function(step name)
  cmake_parse_arguments(S "" "EXPECT;OUT_VAR;ERR_VAR" "COMMAND" ${ARGN})
  if(NOT DEFINED S_EXPECT)
    set(S_EXPECT 0)
  endif()
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${S_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s")
  math(EXPR seconds "${t1} - ${t0}")
  message(STATUS "${name}: exit ${rc} (${seconds} s)")
  if(NOT rc STREQUAL "${S_EXPECT}")
    message(FATAL_ERROR "${name}: expected exit ${S_EXPECT}, got ${rc}\ncommand: ${S_COMMAND}\n"
                        "stdout:\n${out}\nstderr:\n${err}\n(kept ${root})")
  endif()
  if(S_OUT_VAR)
    set(${S_OUT_VAR} "${out}" PARENT_SCOPE)
  endif()
  if(S_ERR_VAR)
    set(${S_ERR_VAR} "${err}" PARENT_SCOPE)
  endif()
endfunction()

function(expect_contains name text part)
  string(FIND "${text}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name}: expected to find\n  ${part}\nin\n${text}\n(kept ${root})")
  endif()
endfunction()

step("install" COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

# The Python package (issue 14), where the build has it: installed under the
# prefix, it imports from there (its libraries by its RPATH) and runs the
# installed paper.yaml with the paper's trajectory hash (kPaperTrajectoryHash
# of REFERENCE_HASHES, tests/reference_hashes.hpp: the one place it is written).
if(PYTHON)
  if(IS_ABSOLUTE "${PYTHON_PACKAGE_DIR}")
    message(FATAL_ERROR "LCFORM_PYTHON_INSTALL_DIR is absolute (${PYTHON_PACKAGE_DIR}): the install test would write outside its prefix")
  endif()
  file(STRINGS "${REFERENCE_HASHES}" definition REGEX "kPaperTrajectoryHash = \"[0-9a-f]+\";")
  string(REGEX MATCH "\"([0-9a-f]+)\"" quoted "${definition}")
  string(LENGTH "${CMAKE_MATCH_1}" digits)
  if(NOT digits EQUAL 16)
    message(FATAL_ERROR "'${REFERENCE_HASHES}' defines no kPaperTrajectoryHash of 16 hex digits (kept ${root})")
  endif()
  set(paper_trajectory_hash "${CMAKE_MATCH_1}")
  step("import the installed lcform (Python)" COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${prefix}/${PYTHON_PACKAGE_DIR}"
       "${PYTHON}" -c "import lcform\nprint(lcform.__file__)\nprint(lcform.run('${prefix}/share/lcform/scenarios/paper.yaml').trajectory_hash)"
       OUT_VAR python_out)
  expect_contains("the installed Python package" "${python_out}" "${prefix}/${PYTHON_PACKAGE_DIR}/lcform/__init__.py")
  expect_contains("the installed Python package's run of paper.yaml (kPaperTrajectoryHash, tests/reference_hashes.hpp)"
                  "${python_out}" "${paper_trajectory_hash}")
endif()

file(COPY "${PROJECT_TEMPLATE}/" DESTINATION "${project}")
set(configure ${CMAKE_COMMAND} -S "${project}" -B "${project}/build" "-DCMAKE_PREFIX_PATH=${prefix}"
              "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
              "-DCMAKE_COMPILE_WARNING_AS_ERROR=${WARNINGS_AS_ERRORS}")
if(CXX_COMPILER_LAUNCHER)
  list(APPEND configure "-DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER}")
endif()
# ccache: paths under the temporary folder hash as relative ones, so a later
# run of this test (another random folder) hits the cache.
step("configure the plugin project" COMMAND ${CMAKE_COMMAND} -E env "CCACHE_BASEDIR=${root}" ${configure}
     OUT_VAR configure_out)
expect_contains("configure" "${configure_out}" "lcform 0.1.0 from ${prefix}/")
step("build the plugin" COMMAND ${CMAKE_COMMAND} -E env "CCACHE_BASEDIR=${root}" ${CMAKE_COMMAND} --build "${project}/build")
set(plugin "${project}/build/libdamped_kanayama.so")

# Every installed example file is valid where it was installed (relative
# paths between them, e.g. a scenario's map, survive the install).
file(GLOB examples "${prefix}/share/lcform/scenarios/*.yaml" "${prefix}/share/lcform/suites/*.yaml"
                   "${prefix}/share/lcform/tuning/*.yaml")
list(LENGTH examples count)
if(count LESS 5)
  message(FATAL_ERROR "only ${count} example files installed (kept ${root})")
endif()
foreach(example ${examples})
  execute_process(COMMAND "${lcform}" validate "${example}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installed ${example} does not validate:\n${err}(kept ${root})")
  endif()
endforeach()
message(STATUS "${count} installed example files validate")

step("lcform --version" COMMAND "${lcform}" --version OUT_VAR version)
expect_contains("--version" "${version}" "data: ${prefix}/share/lcform")

step("lcform list --plugin" COMMAND "${lcform}" list --plugin "${plugin}" OUT_VAR list)
expect_contains("list" "${list}" "  damped_kanayama: Kanayama's law with k3 from a damping ratio (external plugin) [plugin ${plugin}]")
expect_contains("list" "${list}" "    zeta ")

step("run without permission" COMMAND "${lcform}" run "${project}/scenario.yaml" --out "${root}/refused"
     EXPECT 2 ERR_VAR refused)
expect_contains("refused" "${refused}" "key 'plugins[0]'")
expect_contains("refused" "${refused}" "--allow-plugins")

step("run with --plugin" COMMAND "${lcform}" run "${project}/scenario.yaml" --plugin "${plugin}" --quiet
     --out "${root}/external")
step("run the installed paper.yaml" COMMAND "${lcform}" run "${prefix}/share/lcform/scenarios/paper.yaml" --no-plots
     --quiet --out "${root}/paper")
foreach(png paths tracking_errors distances bearing speeds)
  if(NOT EXISTS "${root}/external/${png}.png")
    message(FATAL_ERROR "the installed lcform drew no ${png}.png (kept ${root})")
  endif()
endforeach()
file(READ "${root}/external/summary.json" external)
file(READ "${root}/paper/summary.json" paper)
string(JSON external_hash GET "${external}" provenance trajectory_hash)
string(JSON paper_hash GET "${paper}" provenance trajectory_hash)
string(JSON plugin_path GET "${external}" provenance plugins 0 path)
string(JSON plugin_version GET "${external}" provenance plugins 0 version)
if(NOT external_hash STREQUAL paper_hash)
  message(FATAL_ERROR "the plugin's run differs from the built-in one: ${external_hash} against ${paper_hash} (kept ${root})")
endif()
if(NOT plugin_path STREQUAL plugin OR NOT plugin_version STREQUAL "2.0.0")
  message(FATAL_ERROR "provenance names plugin ${plugin_path} ${plugin_version} (kept ${root})")
endif()
message(STATUS "plugin run = built-in run (trajectory hash ${paper_hash})")

# The example project as installed, against the installed package only.
set(installed_example "${prefix}/share/lcform/examples/external_strategy")
file(GLOB source_files RELATIVE "${EXAMPLE_DIR}" "${EXAMPLE_DIR}/*")
list(REMOVE_ITEM source_files build out)
foreach(f ${source_files})
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${EXAMPLE_DIR}/${f}" "${installed_example}/${f}"
                  RESULT_VARIABLE differs)
  if(differs)
    message(FATAL_ERROR "the installed example lacks ${f} or differs from the source tree's (kept ${root})")
  endif()
endforeach()
# The kit's failures name its installed sources and the installed docs (tests/kit/CMakeLists.txt).
foreach(f share/lcform/testing/conformance.cpp share/lcform/testing/plugin_checks.cpp share/lcform/docs/extending.md)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "${f} is not installed (kept ${root})")
  endif()
endforeach()
file(COPY "${installed_example}/" DESTINATION "${example}")
string(REPLACE "${project}" "${example}" configure_example "${configure}")
step("configure the example" COMMAND ${CMAKE_COMMAND} -E env "CCACHE_BASEDIR=${root}" ${configure_example}
     OUT_VAR configure_out)
expect_contains("configure the example" "${configure_out}" "lcform 0.1.0 from ${prefix}/")
step("build the example" COMMAND ${CMAKE_COMMAND} -E env "CCACHE_BASEDIR=${root}" ${CMAKE_COMMAND} --build "${example}/build")
set(example_plugin "${example}/build/libexternal_strategy.so")
step("the example's tests (lcform::testing)" COMMAND "${example}/build/test_external_strategy" OUT_VAR kit_out)
expect_contains("the example's tests" "${kit_out}" "[  PASSED  ] 2 tests.")

step("lcform list (example)" COMMAND "${lcform}" list --plugin "${example_plugin}" OUT_VAR list)
expect_contains("list" "${list}" "  vortex_field: vortex field round each obstacle towards the target (external example) [plugin ${example_plugin}]")
expect_contains("list" "${list}" "  saturated_bearing: l-psi law with saturated error feedback, k s tanh(e / s) (external example) [exact derivatives] [plugin ${example_plugin}]")

step("run the example's scenario" COMMAND "${lcform}" run "${example}/scenario.yaml" --plugin "${example_plugin}"
     --no-plots --quiet --out "${root}/example_run")
file(READ "${root}/example_run/summary.json" summary)
string(JSON status GET "${summary}" outcome status)
if(NOT status STREQUAL "reached")
  message(FATAL_ERROR "the example's scenario ended as ${status} (kept ${root})")
endif()

step("compare (example suite)" COMMAND "${lcform}" compare "${example}/suite.yaml" --plugin "${example_plugin}"
     --seeds 1 --jobs 2 --no-plots --quiet --out "${root}/example_compare")
file(STRINGS "${root}/example_compare/results.csv" rows)
list(LENGTH rows count)
if(NOT count EQUAL 9)  # the header and 4 methods x 2 families x 1 seed
  message(FATAL_ERROR "results.csv has ${count} lines, expected 9 (kept ${root})")
endif()
foreach(method vortex_field limit_cycle potential_field ompl_path)
  set(found 0)
  foreach(row ${rows})
    if(row MATCHES "^${method},")
      math(EXPR found "${found} + 1")
    endif()
  endforeach()
  if(NOT found EQUAL 2)
    message(FATAL_ERROR "results.csv has ${found} rows of ${method}, expected 2 (kept ${root})")
  endif()
endforeach()

step("tune (example)" COMMAND "${lcform}" tune "${example}/tuning.yaml" --plugin "${example_plugin}"
     --set backend.max_iterations=2 --no-plots --out "${root}/example_tune" OUT_VAR tune_out)
expect_contains("tune" "${tune_out}" "formation.followers[r2].law.k_l: ")
foreach(gain k_l k_psi)
  string(REGEX MATCH "formation\\.followers\\[r2\\]\\.law\\.${gain}: [^\n]*" line "${tune_out}")
  if(NOT line MATCHES "\\(exact derivatives\\)$")
    message(FATAL_ERROR "the tuner does not differentiate ${gain} exactly: '${line}'\n${tune_out}(kept ${root})")
  endif()
endforeach()
message(STATUS "example: kit tests pass, scenario reached, suite compared, k_l and k_psi tuned with exact derivatives")
file(REMOVE_RECURSE "${root}")
