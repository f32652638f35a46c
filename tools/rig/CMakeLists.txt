# The host rig: the simulated board wired to the virtual sawmill, a terminal on its
# operator link, and the firmware in process on it. The firmware's end-to-end tests and
# the bench compose their saws from it; the board itself never sees the plant. It defines
# the firmware's link seams (firmware/seams.hpp) with fault injection, so nothing that
# links it may link firmware_seams.
add_library(saw_rig STATIC src/plant_wiring.cpp src/virtual_saw.cpp src/simulated_saw.cpp
                            src/fault_injection.cpp)
target_include_directories(saw_rig PUBLIC include)
target_link_libraries(saw_rig PUBLIC firmware board_sim plant_sim)
saw_set_warnings(saw_rig)
