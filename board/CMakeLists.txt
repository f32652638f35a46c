# Boards. The simulated one is built for the host; the MCU boards come with their issue.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(sim)
endif()
