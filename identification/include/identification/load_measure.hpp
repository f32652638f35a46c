// The saw's load from its motor's RMS stator current.
//
// An induction motor's stator current is the phasor sum of a magnetising (reactive) part,
// nearly constant, and an active part that grows with the shaft power. So I - I0, the
// paper's measure, barely moves at light load: on the paper's motor a quarter of the
// rated cut raises it by a tenth of its rated rise (docs/plant.md). The estimator's batch
// start is taken exactly there, at the entry feed.
//
// The linearised measure takes the no-load current apart with the no-load power factor
// (the motor's test report) and removes the magnetising part in quadrature:
//   L(I) = (I_N - I0) (sqrt(I^2 - I_q0^2) - I_p0) / (sqrt(I_N^2 - I_q0^2) - I_p0),
//   I_q0 = I0 sqrt(1 - pf0^2),   I_p0 = I0 pf0.
// It is zero at no load, equals the paper's I - I0 at the rated current I_N, and in
// between follows the active current: linear in the cutting power to a few percent (the
// leakage's reactive current, which grows with the load, is what is left).
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace identification {

using control::Real;

enum class LoadMeasure : std::uint8_t {
  paper,       // I - I0
  linearised,  // the active current above no-load, scaled to I - I0 at the rating
  waveform,    // linearised too, from the waveform path (cycle_meter.hpp): its cycle RMS,
               // with the idle current's split that it measures instead of assuming
};

template <Real Scalar>
struct LoadMeasureConfig {
  LoadMeasure measure;
  Scalar no_load_current_a;     // I0, as tracked while the blade runs free
  Scalar no_load_power_factor;  // pf0, nominal
  Scalar rated_current_a;       // I_N, the nameplate's
};

// The no-load current's two parts: I_q0^2 = I0^2 (1 - pf0^2) and I_p0 = I0 pf0.
template <Real Scalar>
constexpr Scalar magnetising_sq_a2(const LoadMeasureConfig<Scalar>& c) {
  const Scalar i0_sq = c.no_load_current_a * c.no_load_current_a;
  return i0_sq * (Scalar{1} - c.no_load_power_factor * c.no_load_power_factor);
}
template <Real Scalar>
constexpr Scalar no_load_active_a(const LoadMeasureConfig<Scalar>& c) {
  return c.no_load_current_a * c.no_load_power_factor;
}

// The measure's scale, or 0 when the configuration leaves nothing to measure (a rated
// current at or under the magnetising one): then the paper's measure is used.
template <Real Scalar>
constexpr Scalar linearised_scale(const LoadMeasureConfig<Scalar>& c) {
  const Scalar i_q0_sq = magnetising_sq_a2(c);
  const Scalar i_p0 = no_load_active_a(c);
  const Scalar rated_sq = c.rated_current_a * c.rated_current_a - i_q0_sq;
  if (!(rated_sq > Scalar{0})) {
    return Scalar{0};
  }
  const Scalar rated_active = control::sqrt(rated_sq) - i_p0;
  const Scalar rated_rise = c.rated_current_a - c.no_load_current_a;
  return rated_active > Scalar{0} && rated_rise > Scalar{0} ? rated_rise / rated_active : Scalar{0};
}

// The measure's constants worked out once, for a caller that converts every mains cycle
// (the 5 ms knot watch). scale 0: the paper's I - I0.
template <Real Scalar>
struct LoadMeasureTerms {
  Scalar scale;
  Scalar magnetising_sq_a2;
  Scalar no_load_active_a;
  Scalar no_load_current_a;
};

template <Real Scalar>
constexpr LoadMeasureTerms<Scalar> terms_of(const LoadMeasureConfig<Scalar>& c) {
  return {c.measure == LoadMeasure::linearised ? linearised_scale(c) : Scalar{0},
          magnetising_sq_a2(c), no_load_active_a(c), c.no_load_current_a};
}

// The load in amperes of the chosen measure; below the magnetising current (noise at no
// load) the active part is taken as zero, so the measure reads -I_p0 scaled, not NaN.
template <Real Scalar>
constexpr Scalar load_from_current_a(Scalar stator_a, const LoadMeasureTerms<Scalar>& t) {
  if (t.scale == Scalar{0}) {
    return stator_a - t.no_load_current_a;
  }
  const Scalar active_sq = stator_a * stator_a - t.magnetising_sq_a2;
  const Scalar active = active_sq > Scalar{0} ? control::sqrt(active_sq) : Scalar{0};
  return t.scale * (active - t.no_load_active_a);
}

template <Real Scalar>
constexpr Scalar load_from_current_a(Scalar stator_a, const LoadMeasureConfig<Scalar>& c) {
  return load_from_current_a(stator_a, terms_of(c));
}

// The stator current at which the measure reads load_a: its inverse, for settings and
// checks given in the measure (the overcurrent trip, the override) that must be told in
// stator amperes.
template <Real Scalar>
constexpr Scalar current_from_load_a(Scalar load_a, const LoadMeasureConfig<Scalar>& c) {
  const Scalar scale = c.measure == LoadMeasure::linearised ? linearised_scale(c) : Scalar{0};
  if (scale == Scalar{0}) {
    return load_a + c.no_load_current_a;
  }
  const Scalar active = load_a / scale + no_load_active_a(c);
  return control::sqrt(active * active + magnetising_sq_a2(c));
}

}  // namespace identification
