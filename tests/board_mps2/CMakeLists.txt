# The emulated board's host-checkable parts: the PIL frame codec, and its wiring
# constants against the simulated board's, which the bench connects it to.
saw_add_test(pil_frame_test SOURCES pil_frame_test.cpp LIBS board_mps2_link)
saw_add_test(mps2_board_test SOURCES mps2_board_test.cpp LIBS board_mps2_link board_sim)
