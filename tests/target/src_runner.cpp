// The target tests' runner (include/gtest/gtest.h): runs every registered test,
// prints GoogleTest-style lines through semihosting, and ends the QEMU run with the
// number of failed tests as its exit status.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <utility>
#include <vector>

#include "board/cortex_m/semihosting.hpp"
#include "board/cortex_m/startup.hpp"
#include "gtest/gtest.h"

extern "C" void initialise_monitor_handles();

namespace testing {
namespace {

struct Entry {
  const char* suite;
  const char* name;
  internal::Factory factory;  // std::function: test images have a heap
};
// Built on first use: the test files' registrations run during static initialisation,
// in an order across files that nothing fixes.
std::vector<Entry>& registry() {
  static std::vector<Entry> entries;
  return entries;
}
bool current_failed = false;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables)

}  // namespace

namespace internal {

bool register_test(const char* suite, const char* name, Factory factory) {
  registry().push_back({suite, name, std::move(factory)});
  return true;
}

void Reporter::operator=(const Message& message) const {
  current_failed = true;
  std::printf("%s:%d: Failure%s\n  %s\n  %s\n", file_, line_, fatal_ ? " (fatal)" : "",
              what_.c_str(), message.str().c_str());
}

}  // namespace internal

int run_all_tests() {
  int failed = 0;
  const int registered = static_cast<int>(registry().size());
  std::printf("[==========] Running %d tests on the target.\n", registered);
  for (const Entry& e : registry()) {
    std::printf("[ RUN      ] %s.%s\n", e.suite, e.name);
    current_failed = false;
    {
      const std::unique_ptr<Test> test(e.factory());
      test->SetUp();
      if (!current_failed) {
        test->TestBody();
      }
      test->TearDown();
    }
    std::printf("%s %s.%s\n", current_failed ? "[  FAILED  ]" : "[       OK ]", e.suite, e.name);
    failed += current_failed ? 1 : 0;
  }
  std::printf("[==========] %d tests, %d failed.\n", registered, failed);
  if (registered == 0) {
    std::printf("no tests registered: an image without tests is a broken build\n");
    return 101;
  }
  return failed > 100 ? 100 : failed;
}

}  // namespace testing

extern "C" int saw_main() {
  initialise_monitor_handles();
  return RUN_ALL_TESTS();
}

extern "C" void saw_after_main(int result) {
  (void)std::fflush(stdout);
  board::cortex_m::semihosting::exit(result);
}
