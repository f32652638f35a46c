# The production board, STM32F407 at 168 MHz. On the host: only the chip-independent
# logic (clock, baud, timer and watchdog arithmetic, the flash store's sector mapping and
# word merge, ADC timing and register packing, the waveform ring's arithmetic, the
# register map, the boot line) for tests/board_stm32f407. Cross-compiled: the
# register-level drivers and the image saw-stm32f407 (.elf, .bin, .map, and split .bin
# files for st-flash).
add_library(stm32f407_logic STATIC src/board_checks.cpp src/boot_report.cpp)
# registers.hpp names its addresses with board/cortex_m's mmio.hpp (a header only), on
# the host too.
target_include_directories(stm32f407_logic PUBLIC include
                           ${CMAKE_CURRENT_SOURCE_DIR}/../cortex_m/include)
target_link_libraries(stm32f407_logic PUBLIC hal)
saw_firmware_library(stm32f407_logic)

if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()

add_library(stm32f407 STATIC
  src/analog.cpp
  src/clock_tree.cpp
  src/flash_store.cpp
  src/gpio.cpp
  src/timers.cpp
  src/usart.cpp
  src/watchdog.cpp
  src/waveform.cpp)
target_link_libraries(stm32f407 PUBLIC stm32f407_logic cortex_m_runtime hal)
saw_firmware_library(stm32f407)

# The budgets (80 KiB flash, 24 KiB RAM) are ASSERTs in the linker script: a bigger
# image does not link.
set(script ${CMAKE_CURRENT_SOURCE_DIR}/stm32f407.ld)
saw_add_image(saw-stm32f407 LINKER_SCRIPT ${script}
  SOURCES src/main.cpp src/vectors.cpp LIBS firmware firmware_seams stm32f407)
# Every input section must be placed by the script: one it does not name fails the link
# instead of landing wherever the linker puts orphans (the parameter sectors included).
target_link_options(saw-stm32f407 PRIVATE -Wl,--orphan-handling=error)

# saw-stm32f407.bin spans sectors 1 and 2 as zeros (the gap between the regions), so
# writing it overwrites the parameters. These two leave them alone (docs/targets.md).
add_custom_command(TARGET saw-stm32f407 POST_BUILD
  COMMAND ${SAW_OBJCOPY} -O binary -j .boot $<TARGET_FILE:saw-stm32f407>
          $<TARGET_FILE_DIR:saw-stm32f407>/saw-stm32f407-boot.bin
  COMMAND ${SAW_OBJCOPY} -O binary -R .boot $<TARGET_FILE:saw-stm32f407>
          $<TARGET_FILE_DIR:saw-stm32f407>/saw-stm32f407-code.bin
  VERBATIM)
