include(GoogleTest)
find_package(GTest REQUIRED)

# saw_add_test(<name> SOURCES <files...> [LIBS <targets...>])
# The one way to register a host test: GoogleTest with the project's test main
# (which arms floating-point traps in the host-asan preset) and the warning policy.
function(saw_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  saw_set_warnings(${name})
  target_link_libraries(${name} PRIVATE saw_test_main GTest::gtest ${ARG_LIBS})
  # Tests find the project's own files (scenarios) from here, wherever they run.
  target_compile_definitions(${name} PRIVATE SAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
endfunction()
