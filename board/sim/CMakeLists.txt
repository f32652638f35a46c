# The simulated board (host only): HAL fakes on a simulated clock, wired to whatever
# Machine its composer gives it (tools/rig wires it to the virtual sawmill).
add_library(board_sim STATIC src/sim_board.cpp src/sim_services.cpp)
target_include_directories(board_sim PUBLIC include)
target_link_libraries(board_sim PUBLIC hal)
saw_set_warnings(board_sim)
