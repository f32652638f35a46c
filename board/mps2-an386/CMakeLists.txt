# The emulated board (QEMU mps2-an386). On the host: the PIL frame codec, which the
# bench shares. Cross-compiled: the drivers, the timer-driven and the PIL images, and
# the timer-driven image's self-checks as target tests.
add_library(board_mps2_link STATIC src/pil_frame.cpp)
target_include_directories(board_mps2_link PUBLIC include)
target_link_libraries(board_mps2_link PUBLIC hal firmware)
saw_firmware_library(board_mps2_link)

if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()

add_library(board_mps2 STATIC src/cmsdk.cpp src/lockstep.cpp src/ram_flash.cpp
                              src/reset_cause.cpp)
target_include_directories(board_mps2 PUBLIC include)
target_link_libraries(board_mps2 PUBLIC board_mps2_link cortex_m_runtime hal firmware)
saw_firmware_library(board_mps2)

set(script ${CMAKE_CURRENT_SOURCE_DIR}/mps2-an386.ld)
saw_add_image(saw-mps2 LINKER_SCRIPT ${script}
  SOURCES src/main.cpp src/vectors.cpp LIBS board_mps2 firmware firmware_seams)
saw_add_image(saw-mps2-pil LINKER_SCRIPT ${script}
  SOURCES src/pil_main.cpp src/vectors.cpp LIBS board_mps2 firmware firmware_seams)

target_include_directories(saw-mps2 PRIVATE src)
