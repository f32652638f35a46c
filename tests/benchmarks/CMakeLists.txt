find_package(benchmark REQUIRED)
add_executable(loop_benchmarks loop_benchmarks.cpp)
saw_set_warnings(loop_benchmarks)
target_link_libraries(loop_benchmarks PRIVATE control identification benchmark::benchmark
                                              benchmark::benchmark_main)

add_executable(tick_workload tick_workload.cpp)
saw_set_warnings(tick_workload)
target_link_libraries(tick_workload PRIVATE control identification)

add_executable(bench_speed bench_speed.cpp)
saw_set_warnings(bench_speed)
target_link_libraries(bench_speed PRIVATE bench_core benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_speed PRIVATE SAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
