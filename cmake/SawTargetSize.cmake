# Prints the code and data size of the cross-compiled libraries after every build,
# so a size regression is visible in the build log.
find_program(SAW_SIZE_TOOL NAMES ${SAW_TOOLCHAIN_PREFIX}size arm-none-eabi-size REQUIRED)

function(saw_print_size)
  set(files)
  foreach(lib IN LISTS ARGN)
    list(APPEND files $<TARGET_FILE:${lib}>)
  endforeach()
  add_custom_target(size ALL
    COMMAND ${SAW_SIZE_TOOL} --format=berkeley --totals ${files}
    DEPENDS ${ARGN}
    COMMENT "Target size (text = flash code and constants, data + bss = RAM)"
    VERBATIM)
endfunction()
