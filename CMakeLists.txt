cmake_minimum_required(VERSION 3.25)
project(saw_feed_controller VERSION 0.1.0 LANGUAGES CXX)

# Firmware code is freestanding C++20: no heap, no exceptions, no RTTI, and only the
# compiler's freestanding headers (<cstdint>, <limits>, <type_traits>, <bit>, ...).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SawWarnings)

option(SAW_BUILD_TESTS "Build host unit tests and benchmarks" ON)
option(SAW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SAW_FP_TRAPS "Trap on invalid, divide-by-zero and overflow in the test main" OFF)
option(SAW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only) instead of their replays" OFF)
option(SAW_COVERAGE "Instrument for line and branch coverage (gcov, tools/coverage), at -O0" OFF)

if(CMAKE_CROSSCOMPILING)
  set(SAW_BUILD_TESTS OFF)
endif()

if(SAW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SAW_COVERAGE)
  if(CMAKE_CROSSCOMPILING OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "SAW_COVERAGE needs the host g++ (gcov, gcovr)")
  endif()
  # -O0 after the build type's flags, so every branch gcov counts is one in the source;
  # atomic counters, because the bench's population runs the loops on several threads.
  add_compile_options(--coverage -fprofile-update=atomic -O0)
  add_link_options(--coverage)
endif()

if(SAW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "SAW_FUZZ needs a host clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library gets libFuzzer's coverage instrumentation and the sanitizers; only the
  # fuzz targets link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CMAKE_CROSSCOMPILING)
  include(SawTargetSize)
  # Target tests: images run under QEMU (CMAKE_CROSSCOMPILING_EMULATOR, the toolchain).
  enable_testing()
endif()

add_subdirectory(hal)
add_subdirectory(control)
add_subdirectory(identification)
add_subdirectory(firmware)
if(NOT CMAKE_CROSSCOMPILING)
  # The virtual sawmill and the simulated board exist only on the host.
  add_subdirectory(tools/plant_sim)
endif()
add_subdirectory(board)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tools/rig)
  add_subdirectory(tools/saw_bench)
endif()

if(SAW_BUILD_TESTS)
  enable_testing()
  include(SawTest)
  add_subdirectory(tests)
elseif(SAW_FUZZ)
  # tools/fuzz builds the fuzz targets alone (tests/CMakeLists.txt adds them otherwise).
  add_subdirectory(tests/fuzz)
endif()

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(tests/target)
  saw_print_size(control identification firmware)
endif()
