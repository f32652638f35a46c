# Fuzz targets (docs in each source). Every target is one LLVMFuzzerTestOneInput:
#  - with SAW_FUZZ (clang, tools/fuzz): linked with libFuzzer, coverage-guided;
#  - otherwise (the host presets, g++): linked with replay_main.cpp and run by ctest
#    over its committed seed corpus and crash regressions, so every found crash stays
#    fixed and every target keeps compiling under the project's warnings.
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})

if(NOT SAW_FUZZ)
  add_library(saw_fuzz_replay_main STATIC replay_main.cpp)
  saw_set_warnings(saw_fuzz_replay_main)
endif()

# saw_add_fuzz(<name> LIBS <targets...>): the executable fuzz_<name> from fuzz_<name>.cpp.
function(saw_add_fuzz name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${target}.cpp)
  saw_set_warnings(${target})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  # The targets find the project's own files (the bench scenario) from here.
  target_compile_definitions(${target} PRIVATE SAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(SAW_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(${target} PRIVATE saw_fuzz_replay_main)
    add_test(NAME fuzz_replay.${name}
             COMMAND ${target} ${fuzz_dir}/corpus/${name} ${fuzz_dir}/regressions/${name})
  endif()
endfunction()

saw_add_fuzz(operator_link LIBS saw_rig)
saw_add_fuzz(parameter_store LIBS firmware)
saw_add_fuzz(scenario LIBS plant_sim)
saw_add_fuzz(load_pipeline LIBS firmware firmware_seams)
