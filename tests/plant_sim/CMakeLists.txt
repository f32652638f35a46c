saw_add_test(scenario_test SOURCES scenario_test.cpp LIBS plant_sim)
saw_add_test(log_profile_test SOURCES log_profile_test.cpp LIBS plant_sim)
saw_add_test(drive_test SOURCES drive_test.cpp LIBS plant_sim)
saw_add_test(sawmill_test SOURCES sawmill_test.cpp LIBS plant_sim)
