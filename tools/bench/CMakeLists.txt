# The bench: the firmware on the simulated board against the virtual sawmill, its
# metrics against the physical limit, and the saw-bench command.
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
add_library(bench_core STATIC src/simulated_saw.cpp src/metrics.cpp src/run.cpp)
target_include_directories(bench_core PUBLIC include)
target_link_libraries(bench_core PUBLIC firmware board_sim plant_sim)
saw_set_warnings(bench_core)
