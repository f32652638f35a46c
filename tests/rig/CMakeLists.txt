saw_add_test(plant_wiring_test SOURCES plant_wiring_test.cpp LIBS saw_rig)
