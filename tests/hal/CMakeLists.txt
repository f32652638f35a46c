saw_add_test(spsc_ring_test SOURCES spsc_ring_test.cpp LIBS hal)
