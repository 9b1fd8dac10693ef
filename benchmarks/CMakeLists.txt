# Google Benchmark benchmarks of the control loop and its scaling (issue 5):
# one executable, lcform_bench; benchmarks/run_all.sh runs it and the
# compare/tune throughput measures and writes one JSON file.
find_package(benchmark REQUIRED)
add_executable(lcform_bench
  bench_main.cpp
  bench_laws.cpp
  bench_step.cpp
  bench_scale.cpp
  bench_run.cpp
  bench_tuning.cpp
  bench_compare.cpp
  bench_map.cpp
  bench_validate.cpp
  bench_plugin.cpp
  bench_moving.cpp
  scale_scenarios.cpp)
target_link_libraries(lcform_bench PRIVATE lcform_experiments benchmark::benchmark lcform_stb lcform_warnings)
target_compile_definitions(lcform_bench PRIVATE LCFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(lcform_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# bench_plugin.cpp loads the copies of the built-in laws from this plugin.
add_subdirectory(plugin)
add_dependencies(lcform_bench lcform_bench_copy_plugin)
target_compile_definitions(lcform_bench PRIVATE LCFORM_BENCH_COPY_PLUGIN="$<TARGET_FILE:lcform_bench_copy_plugin>")

# A small driver for profiling one piece under callgrind (see README.md).
add_executable(lcform_profile_step profile_step.cpp scale_scenarios.cpp)
target_link_libraries(lcform_profile_step PRIVATE lcform_experiments benchmark::benchmark lcform_warnings)
target_compile_definitions(lcform_profile_step PRIVATE LCFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(lcform_profile_step PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
