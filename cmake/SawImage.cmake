# Cortex-M images. saw_add_image(<name> LINKER_SCRIPT <file.ld> SOURCES <files...>
#                                [LIBS <targets...>] [HEAP])
# links <name>.elf with the board's linker script (which INCLUDEs
# board/cortex_m/sections.ld), writes <name>.bin and <name>.map next to it, and prints
# its size after every build. Images without HEAP fail to link if anything pulls in
# malloc or operator new (the ASSERTs in heap_guard.ld).
find_program(SAW_OBJCOPY NAMES ${SAW_TOOLCHAIN_PREFIX}objcopy REQUIRED)

function(saw_add_image name)
  cmake_parse_arguments(ARG "HEAP" "LINKER_SCRIPT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  saw_set_warnings(${name})
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} cortex_m_runtime)
  set(guard "${PROJECT_SOURCE_DIR}/board/cortex_m/heap_guard.ld")
  set(sections_dir "${PROJECT_SOURCE_DIR}/board/cortex_m")
  target_link_options(${name} PRIVATE
    -nostartfiles -Wl,--gc-sections
    -L${sections_dir}
    -T${ARG_LINKER_SCRIPT}
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map
    -Wl,--print-memory-usage)
  if(ARG_HEAP)
    # Test images: the full C library (printf with long long and floating point) on
    # semihosting.
    target_link_options(${name} PRIVATE --specs=rdimon.specs)
  else()
    target_link_options(${name} PRIVATE --specs=nano.specs -T${guard})
  endif()
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${ARG_LINKER_SCRIPT}
                                                           ${sections_dir}/sections.ld)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${SAW_OBJCOPY} -O binary $<TARGET_FILE:${name}>
            $<TARGET_FILE_DIR:${name}>/${name}.bin
    COMMAND ${SAW_SIZE_TOOL} --format=berkeley $<TARGET_FILE:${name}>
    VERBATIM)
endfunction()
