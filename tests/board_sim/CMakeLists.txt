saw_add_test(sim_io_test SOURCES sim_io_test.cpp LIBS board_sim)
saw_add_test(sim_services_test SOURCES sim_services_test.cpp LIBS board_sim)
saw_add_test(sim_parameter_store_test SOURCES sim_parameter_store_test.cpp LIBS board_sim)
