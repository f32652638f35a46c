// Compile-time checks of the HAL's value types, built for the host and the target alike,
// so every HAL header is also proven to compile freestanding for the Cortex-M4.
#include "hal/analog.hpp"
#include "hal/digital.hpp"
#include "hal/parameter_store.hpp"
#include "hal/services.hpp"
#include "hal/spsc_ring.hpp"
#include "hal/status.hpp"
#include "hal/time.hpp"

namespace hal {
namespace {

// Polarity round-trips and inverts as wired.
static_assert(to_level(State::active, Polarity::active_high) == Level::high);
static_assert(to_level(State::active, Polarity::active_low) == Level::low);
static_assert(to_state(Level::low, Polarity::active_low) == State::active);
static_assert(to_state(to_level(State::inactive, Polarity::active_low), Polarity::active_low) ==
              State::inactive);

// Durations are exact in microseconds.
static_assert(Duration::milliseconds(40) == 8 * Duration::milliseconds(5));
static_assert(Duration::milliseconds(40) / Duration::milliseconds(5) == 8);
static_assert(Duration::seconds(1).count_us() == 1000000);
static_assert((Instant::from_boot(Duration::milliseconds(7)) - Instant{}).count_us() == 7000);

// Scaling: nearest count, clipping at both ends, the safe zero for NaN.
constexpr AnalogScaling kBipolar{-100.0F, 100.0F / 2048.0F, 4095};
static_assert(kBipolar.to_counts(0.0F) == 2048);
static_assert(kBipolar.to_counts(-1000.0F) == 0);
static_assert(kBipolar.to_counts(1000.0F) == 4095);
static_assert(kBipolar.to_physical(2048) == 0.0F);

// The two converter wirings, at their ends and their zero; the bipolar one is kBipolar.
static_assert(mid_scale(4095) == 2048 && mid_scale(1023) == 512);
static_assert(bipolar(100.0F, 4095).physical_at_zero == kBipolar.physical_at_zero &&
              bipolar(100.0F, 4095).physical_per_count == kBipolar.physical_per_count);
static_assert(bipolar(100.0F, 4095).to_counts(0.0F) == mid_scale(4095));
static_assert(bipolar(100.0F, 4095).to_physical(0) == -100.0F);
static_assert(unipolar(80.0F, 4095).to_physical(4095) == 80.0F);
static_assert(unipolar(80.0F, 4095).to_physical(0) == 0.0F);

}  // namespace
}  // namespace hal
