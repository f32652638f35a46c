# The tuner's independent reference: the paper's criterion with Eigen, Nelder-Mead.
add_library(control_test_reference STATIC paper_criterion.cpp)
target_link_libraries(control_test_reference PUBLIC control Eigen3::Eigen)
saw_set_warnings(control_test_reference)
# The reference optimiser runs thousands of simulations; optimise it in every preset.
target_compile_options(control_test_reference PRIVATE -O2)

saw_add_test(numeric_test SOURCES numeric_test.cpp LIBS control)
saw_add_test(tuning_model_test SOURCES tuning_model_test.cpp LIBS control)
saw_add_test(stability_test SOURCES stability_test.cpp LIBS control)
saw_add_test(step_cost_test SOURCES step_cost_test.cpp LIBS control control_test_reference)
saw_add_test(self_tuner_test SOURCES self_tuner_test.cpp LIBS control control_test_reference)
saw_add_test(incremental_pid_test SOURCES incremental_pid_test.cpp LIBS control)
saw_add_test(speed_loop_test SOURCES speed_loop_test.cpp LIBS control)
saw_add_test(guards_test SOURCES guards_test.cpp LIBS control)
saw_add_test(load_back_off_test SOURCES load_back_off_test.cpp LIBS control)
saw_add_test(load_rise_watch_test SOURCES load_rise_watch_test.cpp LIBS control)
saw_add_test(seen_speed_test SOURCES seen_speed_test.cpp LIBS control)
saw_add_test(gullet_limit_test SOURCES gullet_limit_test.cpp LIBS control)
