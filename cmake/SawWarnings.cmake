# One warning policy for every target in the project: warnings are errors.
function(saw_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Werror
    -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow
    -Wcast-align -Wold-style-cast -Wnon-virtual-dtor
    -Wimplicit-fallthrough -Wundef)
endfunction()

# Firmware libraries: besides the warnings, no math errno (so sqrt and friends stay
# inline instructions on the target) and nothing that needs a runtime.
function(saw_firmware_library target)
  saw_set_warnings(${target})
  # -Wnull-dereference only here: it fires inside Eigen's inlined allocator in tests.
  target_compile_options(${target} PRIVATE -Wnull-dereference -fno-exceptions -fno-rtti
                                           -fno-math-errno)
endfunction()

# The loops' code: optimised for speed even in the size-optimised MCU build, where the
# 5 ms and 40 ms ticks must stay within their instruction budgets (docs/performance.md:
# -O3 halves the tuner's cost against -O2, for 9 KB of flash). Takes a target, or
# SOURCES and the files of one.
set(SAW_HOT_PATH_FLAGS -O3 CACHE STRING "Optimisation of the loops' code in the MCU build")
function(saw_hot_path target)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  if(NOT CMAKE_CROSSCOMPILING)
    return()  # the host builds are -O2 (or the sanitizers' -O1) already
  endif()
  if(ARG_SOURCES)
    set_property(SOURCE ${ARG_SOURCES} TARGET_DIRECTORY ${target} APPEND PROPERTY
                 COMPILE_OPTIONS ${SAW_HOT_PATH_FLAGS})
  else()
    target_compile_options(${target} PRIVATE ${SAW_HOT_PATH_FLAGS})
  endif()
endfunction()
