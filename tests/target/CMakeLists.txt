# Target tests: the host's control and identification test sources, compiled for the
# Cortex-M4 against a GoogleTest-compatible subset (include/gtest/gtest.h), linked into
# mps2-an386 images and run under QEMU by ctest through CMAKE_CROSSCOMPILING_EMULATOR.
# The semihosting exit code, the number of failed tests, is the verdict.
find_path(SAW_EIGEN_INCLUDE Eigen/Dense PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)

add_library(target_test_runner STATIC src_runner.cpp)
target_include_directories(target_test_runner PUBLIC include)
target_link_libraries(target_test_runner PUBLIC cortex_m_runtime)
saw_set_warnings(target_test_runner)

set(test_script ${PROJECT_SOURCE_DIR}/board/mps2-an386/mps2-an386-test.ld)

# saw_add_target_test(<name> SOURCES <files...> [LIBS <targets...>])
function(saw_add_target_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  saw_add_image(${name} LINKER_SCRIPT ${test_script} HEAP
    SOURCES ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/board/mps2-an386/src/vectors.cpp
    LIBS target_test_runner hal ${ARG_LIBS})
  # The shim must win over any installed GoogleTest; Eigen is header-only.
  target_include_directories(${name} BEFORE PRIVATE include)
  target_include_directories(${name} SYSTEM PRIVATE ${SAW_EIGEN_INCLUDE})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/board/mps2-an386/include)
  target_compile_definitions(${name} PRIVATE SAW_TARGET_ICOUNT_SHIFT=${SAW_TARGET_ICOUNT_SHIFT}
                                             EIGEN_NO_DEBUG)
  add_test(NAME target.${name} COMMAND ${name})
endfunction()

set(control_tests ${PROJECT_SOURCE_DIR}/tests/control)
set(identification_tests ${PROJECT_SOURCE_DIR}/tests/identification)
saw_add_target_test(numeric_target SOURCES ${control_tests}/numeric_test.cpp LIBS control)
saw_add_target_test(incremental_pid_target SOURCES ${control_tests}/incremental_pid_test.cpp
  LIBS control)
saw_add_target_test(speed_loop_target SOURCES ${control_tests}/speed_loop_test.cpp LIBS control)
saw_add_target_test(stability_target SOURCES ${control_tests}/stability_test.cpp LIBS control)
saw_add_target_test(tuning_model_target SOURCES ${control_tests}/tuning_model_test.cpp
  LIBS control)
saw_add_target_test(forgetting_rls_target
  SOURCES ${identification_tests}/forgetting_rls_test.cpp LIBS identification)
saw_add_target_test(kj_estimator_target SOURCES ${identification_tests}/kj_estimator_test.cpp
  LIBS identification)
saw_add_target_test(kj_tracking_target SOURCES ${identification_tests}/kj_tracking_test.cpp
  LIBS identification)
saw_add_target_test(systick_calibration_target SOURCES systick_calibration_test.cpp)

# The tuner against its independent reference (the paper's criterion, Nelder-Mead).
add_library(control_reference_target STATIC ${control_tests}/paper_criterion.cpp)
target_include_directories(control_reference_target SYSTEM PUBLIC ${SAW_EIGEN_INCLUDE})
target_include_directories(control_reference_target PUBLIC ${control_tests})
target_compile_definitions(control_reference_target PUBLIC EIGEN_NO_DEBUG)
target_link_libraries(control_reference_target PUBLIC control)
saw_set_warnings(control_reference_target)
target_compile_options(control_reference_target PRIVATE -O2)
saw_add_target_test(step_cost_target SOURCES ${control_tests}/step_cost_test.cpp
  LIBS control control_reference_target)
saw_add_target_test(self_tuner_target SOURCES ${control_tests}/self_tuner_test.cpp
  LIBS control control_reference_target)

# The timer-driven image's self-checks: board/mps2-an386/src/main.cpp with its probes
# compiled in (board/mps2-an386/src/mps2_checks.hpp, mps2_checks.cpp here): the loop
# periods against the free-running timer, and a hang in either loop reset by the watchdog.
set(mps2_dir ${PROJECT_SOURCE_DIR}/board/mps2-an386)
foreach(check IN ITEMS periods:1 hang-speed:2 hang-load:3)
  string(REPLACE ":" ";" parts ${check})
  list(GET parts 0 check_name)
  list(GET parts 1 check_number)
  set(image saw-mps2-check-${check_name})
  saw_add_image(${image} LINKER_SCRIPT ${test_script} HEAP
    SOURCES ${mps2_dir}/src/main.cpp ${mps2_dir}/src/vectors.cpp mps2_checks.cpp
    LIBS board_mps2 firmware firmware_seams)
  target_compile_definitions(${image} PRIVATE SAW_MPS2_CHECK=${check_number})
  target_include_directories(${image} PRIVATE ${mps2_dir}/src)
  add_test(NAME mps2.${check_name} COMMAND ${image})
endforeach()

# The heap guard: an image that pulls in malloc must fail to link, and say why.
saw_add_image(heap_guard_probe LINKER_SCRIPT ${mps2_dir}/mps2-an386.ld
  SOURCES heap_guard_probe.cpp ${mps2_dir}/src/vectors.cpp LIBS board_mps2)
set_target_properties(heap_guard_probe PROPERTIES EXCLUDE_FROM_ALL TRUE)
add_test(NAME heap_guard COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target heap_guard_probe)
set_tests_properties(heap_guard PROPERTIES
  PASS_REGULAR_EXPRESSION "an allocator was linked into a heap-free image")
