# The virtual sawmill (host only): the plant that the simulated board, the firmware's
# integration tests and the bench all run against. Never re-implemented in a test.
find_package(nlohmann_json 3 REQUIRED)
add_library(plant_sim STATIC src/scenario.cpp src/scenario_log.cpp src/log_profile.cpp src/stem.cpp src/log_scan.cpp src/drive.cpp src/sawmill.cpp
  src/saw_motor.cpp src/saw_load.cpp src/current_transducer.cpp)
target_include_directories(plant_sim PUBLIC include)
target_link_libraries(plant_sim PRIVATE nlohmann_json::nlohmann_json)
saw_set_warnings(plant_sim)
