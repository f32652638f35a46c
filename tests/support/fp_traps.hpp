// Floating-point trap control for the host tests (glibc's feenableexcept).
#pragma once

#include <cfenv>

namespace saw::test {

#ifdef SAW_FP_TRAPS
inline constexpr bool kFpTrapsRequested = true;
#else
inline constexpr bool kFpTrapsRequested = false;
#endif

inline constexpr int kTrappedExceptions = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

inline void arm_fp_traps() {
  feenableexcept(kTrappedExceptions);
}

inline bool fp_traps_armed() {
  return (fegetexcept() & kTrappedExceptions) == kTrappedExceptions;
}

// Runs f with the traps disarmed, for a reference computation in a test that may
// legitimately overflow (an unstable candidate in a reference optimiser, say).
template <typename F>
auto without_fp_traps(F&& f) {
  const int armed = fegetexcept();
  fedisableexcept(FE_ALL_EXCEPT);
  auto result = f();
  feclearexcept(FE_ALL_EXCEPT);
  feenableexcept(armed);
  return result;
}

// The traps disarmed for a scope: for a test that feeds a guard an input whose own
// computation overflows or divides 0 by 0 on purpose, to show the check on its result
// (the MCU has no traps; the host-asan preset's would stop the computation first).
class ScopedFpTrapsOff {
 public:
  ScopedFpTrapsOff() : armed_(fegetexcept()) { fedisableexcept(FE_ALL_EXCEPT); }
  ScopedFpTrapsOff(const ScopedFpTrapsOff&) = delete;
  ScopedFpTrapsOff& operator=(const ScopedFpTrapsOff&) = delete;
  ScopedFpTrapsOff(ScopedFpTrapsOff&&) = delete;
  ScopedFpTrapsOff& operator=(ScopedFpTrapsOff&&) = delete;
  ~ScopedFpTrapsOff() {
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(armed_);
  }

 private:
  int armed_;
};

}  // namespace saw::test
