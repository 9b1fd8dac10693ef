# Plugins for tests/test_plugins.cpp (shared modules, as `lcform --plugin`
# loads them): a good one, one with a wrong ABI tag, one without an entry
# point, one whose names clash with built-in ones.
foreach(name tracker_plugin wrong_abi_plugin no_entry_plugin clash_plugin)
  add_library(lcform_test_${name} MODULE ${name}.cpp)
  target_link_libraries(lcform_test_${name} PRIVATE lcform_controllers lcform_core lcform_warnings)
  add_dependencies(test_plugins lcform_test_${name})
  string(TOUPPER ${name} upper)
  target_compile_definitions(test_plugins PRIVATE LCFORM_TEST_${upper}="$<TARGET_FILE:lcform_test_${name}>")
endforeach()
add_dependencies(test_plugins lcform)
