# Boards. The simulated one exists only on the host. Each MCU board builds its drivers
# and images in the cross preset, and on the host only the logic its host tests check
# (clock arithmetic, frame codecs, the flash store's sector logic).
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(sim)
else()
  include(SawImage)
  add_subdirectory(cortex_m)
endif()
add_subdirectory(mps2-an386)
add_subdirectory(stm32f407)
