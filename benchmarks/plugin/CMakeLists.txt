# The plugin of bench_plugin.cpp: copies of the built-in laws' strategy
# shells (see copy_plugin.cpp), a MODULE as `lcform --plugin` loads it.
add_library(lcform_bench_copy_plugin MODULE
  copy_plugin.cpp
  ${PROJECT_SOURCE_DIR}/controllers/src/kanayama_controller.cpp
  ${PROJECT_SOURCE_DIR}/controllers/src/separation_bearing_controller.cpp
  ${PROJECT_SOURCE_DIR}/controllers/src/separation_separation_controller.cpp)
# The copies' namespace: lcform::controllers becomes lcform::plugin_copy in these files.
target_compile_definitions(lcform_bench_copy_plugin PRIVATE controllers=plugin_copy)
target_link_libraries(lcform_bench_copy_plugin PRIVATE lcform_controllers lcform_core lcform_warnings)
