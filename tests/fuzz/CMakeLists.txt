# libFuzzer targets (clang only): configure a build folder with
# LCFORM_BUILD_FUZZERS=ON, CMAKE_CXX_COMPILER=clang++ and
# CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined (what
# quickstart.sh does for build-asan, where the same libraries also make the
# sanitized test suite); each target adds -fsanitize=fuzzer.
#   fuzz_scenario_loader  the scenario loader and the resolved writer
#   fuzz_suite_loader     the suite loader (lcform compare)
#   fuzz_tuning_loader    the tuning loader (lcform tune)
#   fuzz_overrides        the --set grammar on the paper's scenario
#   fuzz_writers          the CSV and JSON writers with arbitrary names
#   fuzz_step             the simulation step on random valid scenarios (step_scenario.hpp)
add_executable(fuzz_scenario_loader fuzz_scenario_loader.cpp)
target_link_libraries(fuzz_scenario_loader PRIVATE lcform_planners lcform_controllers lcform_core lcform_warnings)
foreach(name fuzz_suite_loader fuzz_tuning_loader fuzz_overrides fuzz_writers fuzz_step)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE lcform_experiments lcform_warnings)
  target_compile_definitions(${name} PRIVATE LCFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
foreach(name fuzz_scenario_loader fuzz_suite_loader fuzz_tuning_loader fuzz_overrides fuzz_writers fuzz_step)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
