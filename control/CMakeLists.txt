# Load-current self-tuning, the PID law and the speed PI. Freestanding: it includes
# nothing but the compiler's freestanding headers and never sees the HAL.
add_library(control STATIC src/self_tuner.cpp src/incremental_pid.cpp)
target_include_directories(control PUBLIC include)
saw_firmware_library(control)
saw_hot_path(control)
