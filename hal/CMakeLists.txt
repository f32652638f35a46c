# The hardware abstraction: small capability interfaces, freestanding. The headers are
# the library; the one source holds compile-time checks of its value types and makes
# every header compile on each preset, the Cortex-M4 included.
add_library(hal STATIC src/compile_time_checks.cpp)
target_include_directories(hal PUBLIC include)
saw_firmware_library(hal)
