# What every Cortex-M image shares: the reset path, the core peripherals and, for test
# images, semihosting.
add_library(cortex_m_runtime STATIC src/core.cpp src/startup.cpp src/semihosting.cpp)
target_include_directories(cortex_m_runtime PUBLIC include)
saw_firmware_library(cortex_m_runtime)
