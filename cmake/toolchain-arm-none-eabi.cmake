# Cortex-M4F, hard-float ABI, bare metal (newlib provides only the startup pieces).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(SAW_TOOLCHAIN_PREFIX arm-none-eabi-)

set(CMAKE_C_COMPILER ${SAW_TOOLCHAIN_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${SAW_TOOLCHAIN_PREFIX}g++)
set(CMAKE_AR ${SAW_TOOLCHAIN_PREFIX}ar)
set(CMAKE_OBJCOPY ${SAW_TOOLCHAIN_PREFIX}objcopy)
# Without a linker script a test executable cannot link; libraries are enough.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(SAW_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT
    "${SAW_CPU_FLAGS} -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections -fno-threadsafe-statics -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${SAW_CPU_FLAGS} -ffunction-sections -fdata-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# Target tests run on the emulated board: ctest prefixes each test's command with this,
# and the image's semihosting exit code is the verdict. Under `timeout`, always: a hung
# image must fail, not stall the run. -icount makes virtual time deterministic.
set(SAW_TARGET_ICOUNT_SHIFT 5)  # 32 ns of virtual time per instruction
set(CMAKE_CROSSCOMPILING_EMULATOR
    timeout;--kill-after=5;300;qemu-system-arm;-M;mps2-an386;-cpu;cortex-m4;-display;none;-monitor;none;-serial;null;-icount;shift=${SAW_TARGET_ICOUNT_SHIFT};-semihosting-config;enable=on,target=native;-kernel)
