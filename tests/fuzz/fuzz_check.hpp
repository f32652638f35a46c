// What every fuzz target does when an invariant fails: say which one, then abort, which
// libFuzzer records as a crash (and saves the input) and the replay ctest as a failure.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace saw::fuzz {

// Not assert(): it must hold in every build type, NDEBUG included.
inline void require(bool holds, const char* invariant) {
  if (!holds) {
    (void)std::fprintf(stderr, "fuzz invariant violated: %s\n", invariant);
    (void)std::fflush(stderr);
    std::abort();
  }
}

}  // namespace saw::fuzz
