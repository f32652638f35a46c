#include "board/stm32f407/clock_tree.hpp"

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/wait.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::with_field;
using cortex_m::write32;
namespace rcc = reg::rcc;

constexpr std::uint32_t kSwsMask = 3U << rcc::kCfgrSwsShift;

// Polls at the slower of the two clocks the wait may run on, so the budget holds.
constexpr std::uint32_t hsi_polls(std::uint32_t budget_us) {
  return polls_for(budget_us, kHsiHz);
}

void select_system_clock(std::uint32_t source) {
  write32(rcc::kCfgr, with_field(read32(rcc::kCfgr), rcc::kCfgrSwShift, 2U, source));
}

// Back to the reset clock: HSI selected and confirmed, every bus at /1, PLL and crystal
// off. The flash keeps its 5 wait states, which are merely slow at 16 MHz. If SWS never
// shows the HSI the core may still run on the PLL or the crystal: then nothing is
// changed (the bus dividers must stay, and neither oscillator can be stopped anyway).
ClockTreeResult fall_back(hal::Status status, ClockFault fault) {
  select_system_clock(rcc::kSwHsi);
  if (!wait_for(rcc::kCfgr, kSwsMask, rcc::kSwHsi << rcc::kCfgrSwsShift,
                polls_for(kClockSwitchBudgetUs, kSysclkHz))) {
    return {status, ClockFault::hsi_not_restored};
  }
  write32(rcc::kCfgr, read32(rcc::kCfgr) & ~rcc::kCfgrBusDividersMask);
  cortex_m::clear_bits32(rcc::kCr, rcc::kCrPllon | rcc::kCrHseon);
  return {status, fault};
}

}  // namespace

ClockTreeResult start_clock_tree() {
  cortex_m::set_bits32(rcc::kCr, rcc::kCrHseon);
  if (!wait_for(rcc::kCr, rcc::kCrHserdy, rcc::kCrHserdy, hsi_polls(kHseStartupBudgetUs))) {
    return fall_back(hal::Status::timeout, ClockFault::hse_not_ready);
  }

  // Voltage scale 1, which 168 MHz needs (RM0090 5.1.4).
  cortex_m::set_bits32(rcc::kApb1enr, rcc::kApb1Pwr);
  static_cast<void>(read32(rcc::kApb1enr));  // the enable takes effect after this read
  cortex_m::set_bits32(reg::pwr::kCr, reg::pwr::kCrVos);

  // Wait states before the frequency rises, with prefetch and both caches (the ART
  // accelerator) on; the read-back is RM0090's check that the new latency is in force.
  write32(reg::flash::kAcr,
          kFlashWaitStates | reg::flash::kAcrPrften | reg::flash::kAcrIcen | reg::flash::kAcrDcen);
  if ((read32(reg::flash::kAcr) & reg::flash::kAcrLatencyMask) != kFlashWaitStates) {
    return fall_back(hal::Status::unavailable, ClockFault::flash_latency);
  }

  // Bus dividers before the switch, so APB1 never exceeds 42 MHz nor APB2 84 MHz.
  std::uint32_t cfgr = read32(rcc::kCfgr);
  cfgr = with_field(cfgr, rcc::kCfgrHpreShift, 4U, 0U);  // AHB /1
  cfgr = with_field(cfgr, rcc::kCfgrPpre1Shift, 3U, apb_prescaler_code(kApb1Divider));
  cfgr = with_field(cfgr, rcc::kCfgrPpre2Shift, 3U, apb_prescaler_code(kApb2Divider));
  write32(rcc::kCfgr, cfgr);

  // The PLL may only be configured while it is off. It is out of reset; a debugger or a
  // boot loader may have left it on, so stop it first. The read-back shows the value took.
  if ((read32(rcc::kCr) & rcc::kCrPllon) != 0U) {
    cortex_m::clear_bits32(rcc::kCr, rcc::kCrPllon);
    if (!wait_for(rcc::kCr, rcc::kCrPllrdy, 0U, hsi_polls(kPllLockBudgetUs))) {
      return fall_back(hal::Status::unavailable, ClockFault::pll_config);
    }
  }
  const std::uint32_t pllcfgr = pllcfgr_value(read32(rcc::kPllcfgr), kPll, true);
  write32(rcc::kPllcfgr, pllcfgr);
  if (read32(rcc::kPllcfgr) != pllcfgr) {
    return fall_back(hal::Status::unavailable, ClockFault::pll_config);
  }
  cortex_m::set_bits32(rcc::kCr, rcc::kCrPllon);
  if (!wait_for(rcc::kCr, rcc::kCrPllrdy, rcc::kCrPllrdy, hsi_polls(kPllLockBudgetUs))) {
    return fall_back(hal::Status::timeout, ClockFault::pll_not_locked);
  }

  select_system_clock(rcc::kSwPll);
  // Once switched the polls run at 168 MHz: budget them at that rate.
  if (!wait_for(rcc::kCfgr, kSwsMask, rcc::kSwPll << rcc::kCfgrSwsShift,
                polls_for(kClockSwitchBudgetUs, kSysclkHz))) {
    return fall_back(hal::Status::timeout, ClockFault::switch_failed);
  }
  return {hal::Status::ok, ClockFault::none};
}

}  // namespace board::stm32f407
