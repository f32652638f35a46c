saw_add_test(text_test SOURCES text_test.cpp LIBS firmware)
saw_add_test(handover_test SOURCES handover_test.cpp LIBS firmware)
saw_add_test(parameter_storage_test SOURCES parameter_storage_test.cpp LIBS firmware board_sim)
saw_add_test(full_cycle_test SOURCES full_cycle_test.cpp LIBS firmware board_sim)
