find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(saw_test_main STATIC support/test_main.cpp)
target_include_directories(saw_test_main PUBLIC support)
target_link_libraries(saw_test_main PUBLIC GTest::gtest Eigen3::Eigen)
saw_set_warnings(saw_test_main)
if(SAW_FP_TRAPS)
  target_compile_definitions(saw_test_main PUBLIC SAW_FP_TRAPS=1)
endif()

saw_add_test(support_test SOURCES support/fp_traps_test.cpp)

add_subdirectory(control)
add_subdirectory(identification)
add_subdirectory(plant_sim)
add_subdirectory(board_sim)
add_subdirectory(firmware)
add_subdirectory(bench)
add_subdirectory(benchmarks)
