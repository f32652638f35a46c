// The timer-driven image's self-checks, compiled in only for its target tests
// (SAW_MPS2_CHECK = 1: loop periods; 2 and 3: a hang in the 5 ms or the 40 ms loop).
// In the production image (0) every hook is empty. The checks report by semihosting and
// end the QEMU run with their verdict as its exit status.
#pragma once

#include <cstdint>

#include "board/cortex_m/core.hpp"
#include "board/mps2/cmsdk.hpp"
#include "board/mps2/pil_frame.hpp"
#include "board/mps2/pins.hpp"
#include "board/mps2/reset_cause.hpp"
#include "firmware/records.hpp"

#ifndef SAW_MPS2_CHECK
#define SAW_MPS2_CHECK 0
#endif

#if SAW_MPS2_CHECK != 0
#include "board/cortex_m/semihosting.hpp"
#endif

namespace board::mps2::checks {

inline constexpr int kCheck = SAW_MPS2_CHECK;
inline constexpr int kNone = 0;
inline constexpr int kPeriods = 1;
inline constexpr int kHangSpeed = 2;
inline constexpr int kHangLoad = 3;

#if SAW_MPS2_CHECK == 0
inline void at_boot(pil::ResetCause /*cause*/, const PinImage& /*pins*/) {}
inline void install(CmsdkTimer& /*speed*/, CmsdkTimer& /*load*/, FreeRunningClock& /*clock*/,
                    PinImage& /*pins*/) {}
inline void in_main_loop(const firmware::FastStatus& /*status*/) {}
inline void on_watchdog_interrupt(FreeRunningClock& /*clock*/, const PinImage& /*pins*/) {}
[[noreturn]] inline void after_main(int /*result*/) {
  cortex_m::system_reset();
}
#else
void at_boot(pil::ResetCause cause, const PinImage& pins);
void install(CmsdkTimer& speed, CmsdkTimer& load, FreeRunningClock& clock, PinImage& pins);
void in_main_loop(const firmware::FastStatus& status);
// After the NMI handler has dropped the outputs: what it left them at, kept for the next boot.
void on_watchdog_interrupt(FreeRunningClock& clock, const PinImage& pins);
[[noreturn]] inline void after_main(int result) {
  cortex_m::semihosting::exit(result);
}
#endif

}  // namespace board::mps2::checks
