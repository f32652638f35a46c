#include "firmware/load_meter.hpp"

#include "control/numeric.hpp"

namespace firmware {
namespace {

// The no-load current's tracking: a first-order filter of about a second (at 40 ms),
// held within +-25 % of the nominal value.
constexpr float kI0Smoothing = 0.04F;
constexpr float kI0Band = 0.25F;

// The blade is surely out of the wood, and the saw turns: the current is its no-load.
bool idling(CycleState s) {
  return s == CycleState::idle || s == CycleState::approach || s == CycleState::set_next_board;
}

}  // namespace

void LoadMeter::start(const Config& c) {
  no_load_current_a_ = c.no_load_current_a;
  no_load_active_a_ = c.no_load_current_a * c.no_load_power_factor;
  no_load_reactive_a_ =
      c.no_load_current_a * control::sqrt(1.0F - c.no_load_power_factor * c.no_load_power_factor);
  idled_on_mains_ = false;
}

// Each saw's I0 differs from the nominal and drifts with temperature and belt tension; a
// 0.3 A error is 8 % of K_j at the entry.
void LoadMeter::track(const TickWindow& w, float saw_current_a, const Config& c) {
  const float nominal = c.no_load_current_a;
  if (idling(w.state)) {
    no_load_current_a_ += kI0Smoothing * (saw_current_a - no_load_current_a_);
    if (w.mains.cycles > 0U) {
      // The first idling window on the mains is taken whole, not filtered in from the
      // nominal split, which is only a guess.
      const float k = idled_on_mains_ ? kI0Smoothing : 1.0F;
      no_load_active_a_ += k * (w.mains.active_current_a - no_load_active_a_);
      no_load_reactive_a_ += k * (w.mains.reactive_current_a - no_load_reactive_a_);
      idled_on_mains_ = true;
    }
  }
  no_load_current_a_ =
      control::clamp(no_load_current_a_, (1.0F - kI0Band) * nominal, (1.0F + kI0Band) * nominal);
  no_load_reactive_a_ =
      control::clamp(no_load_reactive_a_, (1.0F - kI0Band) * nominal, (1.0F + kI0Band) * nominal);
  no_load_active_a_ = control::clamp(no_load_active_a_, 0.0F, 0.5F * nominal);
}

LoadMeter::Reading LoadMeter::measure(const TickWindow& w, float saw_current_a, const Config& c) {
  track(w, saw_current_a, c);
  using identification::LoadMeasure;
  const auto chosen = static_cast<LoadMeasure>(c.load_measure);
  if (chosen == LoadMeasure::waveform && w.mains.cycles > 0U && idled_on_mains_) {
    // The waveform path's own cycle RMS current, linearised against the magnetising
    // current it measured at idle: no transducer lag, and no power factor assumed.
    const float i0 = control::sqrt(no_load_active_a_ * no_load_active_a_ +
                                   no_load_reactive_a_ * no_load_reactive_a_);
    const identification::LoadMeasureConfig<float> m{LoadMeasure::linearised, i0,
                                                     no_load_active_a_ / i0, c.current_base_a};
    return {identification::load_from_current_a(w.mains.current_a, m),
            identification::load_from_current_a(i0 + c.current_setpoint_a, m), chosen, i0, m};
  }
  const LoadMeasure used = chosen == LoadMeasure::waveform ? LoadMeasure::linearised : chosen;
  const identification::LoadMeasureConfig<float> m{used, no_load_current_a_, c.no_load_power_factor,
                                                   c.current_base_a};
  return {identification::load_from_current_a(saw_current_a, m),
          identification::load_from_current_a(no_load_current_a_ + c.current_setpoint_a, m), used,
          no_load_current_a_, m};
}

}  // namespace firmware
