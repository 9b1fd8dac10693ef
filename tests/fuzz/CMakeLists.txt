# libFuzzer target for the scenario loader (clang only): configure a build
# folder of its own with LCFORM_BUILD_FUZZERS=ON, CMAKE_CXX_COMPILER=clang++
# and CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined (what
# `./quickstart.sh fuzz` does); the target adds -fsanitize=fuzzer.
add_executable(fuzz_scenario_loader fuzz_scenario_loader.cpp)
target_link_libraries(fuzz_scenario_loader PRIVATE lcform_planners lcform_controllers lcform_core lcform_warnings)
target_compile_options(fuzz_scenario_loader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_scenario_loader PRIVATE -fsanitize=fuzzer)
