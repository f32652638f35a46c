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
