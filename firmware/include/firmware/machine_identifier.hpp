// What the 40 ms loop learns of the machine from its own moves, so that nothing of the
// saw's dynamics need come from the bench or a commissioning sheet:
// - T_j, the lag of the load measure behind the feed: from the entry, where the feed is
//   constant and the load steps at the face. The fit (integral_fit.hpp) takes the law
//   T_j dI/dt + I = K_j n from the second window in the wood (the first spans the face)
//   to the end of the entry. It is the lag the load loop sees: the saw's mechanics plus
//   the measurement chain (the transducer's averaging, or half a mains cycle).
// - K_m, the carriage's acceleration per ampere of armature current, and the rolling
//   friction: from the approach move, on the 5 ms samples. K_m gives T_N, the 63 % time
//   of the closed speed loop, through the loop's own PI and the drive's small lags
//   (speed_loop_design.hpp).
// A fit that fails (no excitation, a value out of its physical range, a non-finite
// sample) leaves the last value; until the first fit the values are the configured
// nominal ones. Each new fit is averaged with the ones before over up to kMemory moves:
// these are properties of the saw, not of one log.
#pragma once

#include <cstdint>

#include "firmware/config.hpp"
#include "firmware/records.hpp"
#include "identification/integral_fit.hpp"

namespace firmware {

struct MachineLags {
  float load_lag_s;                     // T_j as identified (nominal until the first entry)
  float speed_lag_s;                    // T_N as identified (nominal until the first approach)
  float acceleration_rpm_per_s_per_a;   // K_m (0 until the first approach)
  std::uint32_t load_fits;              // entries fitted since start
  std::uint32_t speed_fits;             // approaches fitted since start
  identification::FitStatus last_load;  // how the last entry's fit ended
  identification::FitStatus last_speed;
};

class MachineIdentifier {
 public:
  static constexpr std::uint32_t kMemory = 4;

  void start(const Config& c);
  // One window: the load measure and the mean speed the 40 ms loop computed from it.
  void observe(const TickWindow& w, float load_a, float speed_rpm, const Config& c);
  const MachineLags& lags() const { return lags_; }
  // The deceleration the drive can give this carriage with its log: the identified K_m
  // at the PI's current limit, less a share kBrakingReserve kept for the PI to regulate.
  // 0 until an approach has been fitted.
  float braking_m_s2(const Config& c) const;
  static constexpr float kBrakingReserve = 0.15F;

 private:
  void observe_entry(float load_a, float speed_rpm);
  void finish_entry();
  void observe_approach(const TickWindow& w);
  void finish_approach(const Config& c);

  MachineLags lags_{};
  identification::IntegralFit<float> entry_fit_{};
  identification::IntegralFit<float> approach_fit_{};
  // The entry: windows in the wood so far, the previous window's mean, and the running
  // integrals from t0, the end of the second window in the wood.
  std::uint32_t entry_windows_ = 0;
  float previous_load_a_ = 0.0F;
  float start_load_a_ = 0.0F;
  float load_integral_a_s_ = 0.0F;
  float speed_integral_rpm_s_ = 0.0F;
  bool load_row_pending_ = false;  // a row waits for the next window's mean
  // The approach: from the first sample above the breakaway speed.
  bool approach_started_ = false;
  std::uint32_t approach_samples_ = 0;
  float approach_start_rpm_ = 0.0F;
  float previous_armature_a_ = 0.0F;
  float current_integral_a_s_ = 0.0F;
  CycleState previous_state_ = CycleState::idle;
};

}  // namespace firmware
