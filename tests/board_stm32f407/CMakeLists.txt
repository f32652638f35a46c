# The STM32F407 board's chip-independent logic (board/stm32f407, library stm32f407_logic):
# the numbers its drivers program, checked on the host.
saw_add_test(stm32f407_clock_test SOURCES clock_test.cpp LIBS stm32f407_logic)
saw_add_test(stm32f407_timing_test SOURCES timing_test.cpp LIBS stm32f407_logic)
saw_add_test(stm32f407_flash_layout_test SOURCES flash_layout_test.cpp LIBS stm32f407_logic)
# board_sim for its board.hpp: the production board must match the simulated one.
saw_add_test(stm32f407_board_test SOURCES board_test.cpp LIBS stm32f407_logic board_sim)
saw_add_test(stm32f407_registers_test SOURCES registers_test.cpp LIBS stm32f407_logic)
saw_add_test(stm32f407_waveform_test SOURCES waveform_test.cpp LIBS stm32f407_logic)
saw_add_test(stm32f407_boot_report_test SOURCES boot_report_test.cpp LIBS stm32f407_logic)
# Reads board/stm32f407/stm32f407.ld from the source tree (SAW_SOURCE_DIR, saw_add_test).
saw_add_test(stm32f407_linker_script_test SOURCES linker_script_test.cpp LIBS stm32f407_logic)
