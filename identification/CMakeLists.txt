# Identification of the feed-to-load gain K_j. Freestanding; it uses control's
# freestanding scalar math (numeric.hpp) and nothing else of control.
add_library(identification STATIC src/kj_estimator.cpp)
target_include_directories(identification PUBLIC include)
target_link_libraries(identification PUBLIC control)
saw_firmware_library(identification)
saw_hot_path(identification)
