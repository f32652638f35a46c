// Must not link: a heap-free image that calls malloc. The test heap_guard builds it and
// expects the linker's refusal (board/cortex_m/heap_guard.ld).
#include <cstdlib>

extern "C" int saw_main() {
  void* p = std::malloc(16);  // NOLINT(cppcoreguidelines-no-malloc,hicpp-no-malloc): the probe
  return p != nullptr ? 0 : 1;
}

extern "C" void saw_after_main(int /*result*/) {
  for (;;) {
  }
}
