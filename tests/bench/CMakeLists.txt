saw_add_test(bench_cli_test SOURCES cli_test.cpp LIBS bench_core)
saw_add_test(bench_metrics_test SOURCES metrics_test.cpp LIBS bench_core)
saw_add_test(bench_mill_link_test SOURCES mill_link_test.cpp LIBS bench_core)
saw_add_test(bench_population_test SOURCES population_test.cpp LIBS bench_core)
saw_add_test(bench_outputs_test SOURCES outputs_test.cpp LIBS bench_core)
# The paper's scenario against the issue's thresholds, and saw-bench as a user runs it.
saw_add_test(bench_paper_test SOURCES paper_test.cpp LIBS bench_core)
target_compile_definitions(bench_paper_test PRIVATE SAW_BENCH="$<TARGET_FILE:saw-bench>")
add_dependencies(bench_paper_test saw-bench)
# The PIL target against the host one; runs the cortex-m4 preset's image under QEMU.
saw_add_test(bench_pil_test SOURCES pil_test.cpp LIBS bench_core)
target_compile_definitions(bench_pil_test PRIVATE SAW_BENCH="$<TARGET_FILE:saw-bench>")
add_dependencies(bench_pil_test saw-bench)
# The reliability campaign: the fault matrix and the no-false-trip run (docs/reliability.md).
saw_add_test(bench_reliability_test SOURCES reliability_test.cpp LIBS bench_core)
# The constant-feed comparator: the feed search, its first guess, the search on the bench.
saw_add_test(bench_constant_feed_test SOURCES constant_feed_test.cpp LIBS bench_core)
saw_add_test(bench_causal_floor_test SOURCES causal_floor_test.cpp LIBS bench_core)
saw_add_test(bench_log_features_test SOURCES log_features_test.cpp LIBS bench_core)
saw_add_test(bench_scenarios_test SOURCES scenarios_test.cpp LIBS bench_core)
saw_add_test(bench_passes_test SOURCES passes_test.cpp LIBS bench_core)
saw_add_test(bench_whole_log_draw_test SOURCES whole_log_draw_test.cpp LIBS bench_core)
saw_add_test(bench_gullet_test SOURCES gullet_test.cpp LIBS bench_core)
saw_add_test(bench_knot_metrics_test SOURCES knot_metrics_test.cpp LIBS bench_core)
