# The bench: the firmware on the simulated board against the virtual sawmill, its
# metrics against the physical limit, and the saw-bench command.
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
add_library(bench_core STATIC
  src/qemu_saw.cpp src/metrics.cpp src/knot_metrics.cpp src/knot_report.cpp src/constant_feed.cpp src/constant_feed_run.cpp src/run.cpp src/true_gain.cpp
  src/speed_lag_truth.cpp src/causal_floor.cpp src/preview_floor.cpp
  src/machine_spread.cpp
  src/cli.cpp src/log_features.cpp src/whole_log_draw.cpp src/outputs.cpp src/population.cpp src/qemu_link.cpp
  src/passes.cpp src/mill_link.cpp src/fault_matrix.cpp src/fault_cases.cpp src/fault_cases_system.cpp src/fault_report.cpp)
target_include_directories(bench_core PUBLIC include)
target_link_libraries(bench_core PUBLIC saw_rig firmware board_sim board_mps2_link plant_sim
  nlohmann_json::nlohmann_json Threads::Threads)
saw_set_warnings(bench_core)
# Where the cortex-m4 preset leaves the PIL image (bench::default_pil_image).
target_compile_definitions(bench_core PRIVATE SAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(saw-bench src/main.cpp)
target_link_libraries(saw-bench PRIVATE bench_core)
# The population's saw is the paper's, read from the project's copy of its scenario.
target_compile_definitions(saw-bench PRIVATE SAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
saw_set_warnings(saw-bench)

# The reliability campaign: the fault matrix and the no-false-trip run (docs/reliability.md).
add_executable(saw-reliability src/reliability_main.cpp)
target_link_libraries(saw-reliability PRIVATE bench_core)
target_compile_definitions(saw-reliability PRIVATE SAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
saw_set_warnings(saw-reliability)
