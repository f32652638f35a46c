// Self-tuning of the load-current PID (paper section 3.2), in bounded time.
//
// The optimal normalised gains G* = K_N K_j P* depend on the plant only through
// w = r / g_pu^2 (see step_cost.hpp). configure() therefore solves the optimisation
// once, for a table of w values, and every 40 ms tune() interpolates the table at the
// current w and polishes the result with a fixed number of Levenberg-Marquardt steps.
// Neither call iterates to a tolerance: both have a fixed worst-case amount of work.
// Every coefficient set tune() returns keeps the identified closed loop's poles inside
// max_pole_radius (Jury test); if that cannot be had it keeps the last one that did.
#pragma once

#include <cstdint>

#include "control/gain_refinement.hpp"
#include "control/numeric.hpp"
#include "control/pid_coefficients.hpp"
#include "control/tuning_model.hpp"

namespace control {

template <Real Scalar>
struct SelfTunerConfig {
  Scalar sample_period_s = static_cast<Scalar>(0.04);             // T, the load-current loop period
  Scalar speed_loop_time_constant_s = static_cast<Scalar>(0.05);  // T_N of the closed speed loop
  Scalar load_time_constant_s = static_cast<Scalar>(0.15);        // T_j, saw wheel inertia
  Scalar speed_loop_gain = Scalar{1};   // K_N: rpm of speed per rpm of speed reference
  Scalar control_weight = Scalar{0.5};  // r: weight of du^2 against e^2, both per-unit
  // The least w = r / (K_N K_j n_base / I_base)^2 the criterion is minimised for; the
  // paper's w falls as 1 / K_j^2, and 0 keeps it so.
  Scalar min_weight = Scalar{0};
  Scalar current_base_a =
      static_cast<Scalar>(35.9);         // 1 pu of load current: saw motor rated current
  Scalar speed_base_rpm = Scalar{1500};  // 1 pu of speed reference: DC motor rated speed
  int horizon_samples = 40;              // N: J sums k = 0..N (1.6 s at 40 ms)
  Scalar max_pole_radius =
      static_cast<Scalar>(0.98);  // every returned P keeps the poles inside this
  int refine_iterations = 3;      // Levenberg-Marquardt steps per tune()
};

enum class TunerError : std::uint8_t {
  none,
  invalid_model,  // a period or time constant is not positive and finite
  invalid_speed_loop_gain,
  invalid_weight,
  invalid_base,
  invalid_horizon,
  invalid_pole_radius,  // not in (0, 1], or the plant's own poles lie outside it
  invalid_refinement,
  table_build_failed,
};

enum class TuneStatus : std::uint8_t {
  ok,
  extrapolated,      // w outside the table: clamped to its end, then refined
  kept_last_stable,  // no stable coefficients for this K_j; the previous set is kept
  invalid_estimate,  // K_j not finite and positive; the previous set is kept
  not_configured,    // configure() has not succeeded; coefficients are zero (feed held)
};

template <Real Scalar>
struct TuneResult {
  PidCoefficients<Scalar> coefficients;  // rpm per A
  Scalar cost_pu;  // J for a 1 pu reference step, e and du per-unit; +inf if not computed
  Scalar weight;   // w = r / g_pu^2 used for this result
  TuneStatus status;
};

template <Real Scalar>
class SelfTuner {
 public:
  static constexpr int kTableSize = 49;
  static constexpr int kMaxHorizon = 400;
  static constexpr int kMaxRefineIterations = 20;
  // Table span: w from 1e-4 to 1e2, eight points per decade. Nominal logs sit near
  // w = 0.2; K_j from 0.1x to 10x nominal stays inside.
  static constexpr Scalar kLog10WeightMin = Scalar{-4};
  static constexpr Scalar kLog10WeightMax = Scalar{2};
  static constexpr int kAnchorIterations = 100;
  // Far outside any saw: an estimate beyond these is refused, not tuned for.
  static constexpr Scalar kMinKjAPerRpm = static_cast<Scalar>(1e-9);
  static constexpr Scalar kMaxKjAPerRpm = static_cast<Scalar>(1e3);
  static constexpr Scalar kMinLoopGainPu = static_cast<Scalar>(1e-6);
  static constexpr Scalar kMaxLoopGainPu = static_cast<Scalar>(1e6);
  static constexpr int kContinuationIterations = 20;

  SelfTuner() = default;

  // Validates the configuration and builds the table. Runs at start-up or on a
  // parameter change, never in the 40 ms tick. On error nothing changes: the previous
  // configuration stays in force, or the tuner stays unconfigured if it had none.
  TunerError configure(const SelfTunerConfig<Scalar>& config);

  TuneResult<Scalar> tune(Scalar kj_a_per_rpm);

  bool configured() const { return configured_; }
  const SelfTunerConfig<Scalar>& config() const { return config_; }
  const TuningModel<Scalar>& model() const { return model_; }
  PidCoefficients<Scalar> table_entry(int index) const { return table_[index]; }
  Scalar table_weight(int index) const;
  // Coefficients of the last successful tune(), zero before the first; they survive a
  // reconfiguration.
  const PidCoefficients<Scalar>& last_stable() const { return last_stable_; }
  std::uint32_t fallback_count() const { return fallback_count_; }

 private:
  static TunerError validate(const SelfTunerConfig<Scalar>& config);
  TuneResult<Scalar> fallback(TuneStatus status, Scalar weight);

  SelfTunerConfig<Scalar> config_{};
  TuningModel<Scalar> model_{};
  PidCoefficients<Scalar> table_[kTableSize] = {};
  PidCoefficients<Scalar> last_stable_{Scalar{0}, Scalar{0}, Scalar{0}};
  std::uint32_t fallback_count_ = 0;
  bool configured_ = false;
};

namespace detail {

template <Real Scalar>
constexpr Scalar log_weight_step() {
  constexpr auto kLn10 = static_cast<Scalar>(2.30258509299404568401799145468436421L);
  return (SelfTuner<Scalar>::kLog10WeightMax - SelfTuner<Scalar>::kLog10WeightMin) * kLn10 /
         static_cast<Scalar>(SelfTuner<Scalar>::kTableSize - 1);
}

template <Real Scalar>
constexpr Scalar log_weight_min() {
  constexpr auto kLn10 = static_cast<Scalar>(2.30258509299404568401799145468436421L);
  return SelfTuner<Scalar>::kLog10WeightMin * kLn10;
}

}  // namespace detail

template <Real Scalar>
Scalar SelfTuner<Scalar>::table_weight(int index) const {
  return exp(detail::log_weight_min<Scalar>() +
             static_cast<Scalar>(index) * detail::log_weight_step<Scalar>());
}

template <Real Scalar>
TunerError SelfTuner<Scalar>::validate(const SelfTunerConfig<Scalar>& c) {
  const auto positive = [](Scalar v) { return is_finite(v) && v > Scalar{0}; };
  if (discretise_tuning_model(c.sample_period_s, c.speed_loop_time_constant_s,
                              c.load_time_constant_s)
          .error != ModelError::none) {
    return TunerError::invalid_model;
  }
  if (!positive(c.speed_loop_gain) || c.speed_loop_gain > static_cast<Scalar>(1e3)) {
    return TunerError::invalid_speed_loop_gain;
  }
  const auto weight_ok = [](Scalar w) {
    return is_finite(w) && w >= Scalar{0} && w <= static_cast<Scalar>(1e6);
  };
  if (!weight_ok(c.control_weight) || !weight_ok(c.min_weight)) {
    return TunerError::invalid_weight;
  }
  const auto base_ok = [](Scalar v) {
    return is_finite(v) && v >= static_cast<Scalar>(1e-3) && v <= static_cast<Scalar>(1e6);
  };
  if (!base_ok(c.current_base_a) || !base_ok(c.speed_base_rpm)) {
    return TunerError::invalid_base;
  }
  if (c.horizon_samples < 4 || c.horizon_samples > kMaxHorizon) {
    return TunerError::invalid_horizon;
  }
  if (!positive(c.max_pole_radius) || c.max_pole_radius > Scalar{1}) {
    return TunerError::invalid_pole_radius;
  }
  if (c.refine_iterations < 0 || c.refine_iterations > kMaxRefineIterations) {
    return TunerError::invalid_refinement;
  }
  return TunerError::none;
}

template <Real Scalar>
TunerError SelfTuner<Scalar>::configure(const SelfTunerConfig<Scalar>& config) {
  if (const TunerError error = validate(config); error != TunerError::none) {
    return error;
  }
  const auto discretised = discretise_tuning_model(
      config.sample_period_s, config.speed_loop_time_constant_s, config.load_time_constant_s);
  if (discretised.error != ModelError::none) {
    return TunerError::invalid_model;
  }
  const TuningModel<Scalar>& m = discretised.model;
  // Start: zeros on the plant poles, G = kappa A, leaving an integrator loop whose
  // poles solve 1 + (kappa b0 - 1) q^-1 + kappa b1 q^-2 = 0; kappa (b0 + b1) = 1/2
  // makes that stable for any plant, so the only poles left are the plant's own.
  const Scalar kappa = Scalar{0.5} / (m.b0 + m.b1);
  const PidCoefficients<Scalar> start{kappa, kappa * m.a1, kappa * m.a2};
  if (!closed_loop_stable(m, start, config.max_pole_radius)) {
    return TunerError::invalid_pole_radius;
  }
  // Built aside and committed only when complete: a failed reconfiguration leaves the
  // previous table, model and configuration in force.
  PidCoefficients<Scalar> table[kTableSize] = {};
  const auto solve_at = [&](int index, const PidCoefficients<Scalar>& from, int iterations) {
    const RefinementProblem<Scalar> problem{m, table_weight(index), config.horizon_samples,
                                            config.max_pole_radius};
    const auto solved = refine_gains(problem, from, iterations);
    table[index] = solved.normalised;
    return is_finite(solved.cost);
  };
  // Anchor at w = 1, then continuation outwards: each entry starts from its neighbour.
  constexpr int kAnchor = static_cast<int>(-kLog10WeightMin * static_cast<Scalar>(kTableSize - 1) /
                                           (kLog10WeightMax - kLog10WeightMin));
  static_assert(kAnchor > 0 && kAnchor < kTableSize - 1, "w = 1 must lie inside the table");
  bool built = solve_at(kAnchor, start, kAnchorIterations);
  for (int i = kAnchor + 1; built && i < kTableSize; ++i) {
    built = solve_at(i, table[i - 1], kContinuationIterations);
  }
  for (int i = kAnchor - 1; built && i >= 0; --i) {
    built = solve_at(i, table[i + 1], kContinuationIterations);
  }
  if (!built) {
    return TunerError::table_build_failed;
  }
  for (int i = 0; i < kTableSize; ++i) {
    table_[i] = table[i];
  }
  config_ = config;
  model_ = m;
  configured_ = true;
  return TunerError::none;
}

template <Real Scalar>
TuneResult<Scalar> SelfTuner<Scalar>::fallback(TuneStatus status, Scalar weight) {
  ++fallback_count_;
  return {last_stable_, std::numeric_limits<Scalar>::infinity(), weight, status};
}

template <Real Scalar>
TuneResult<Scalar> SelfTuner<Scalar>::tune(Scalar kj_a_per_rpm) {
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  if (!configured_) {
    return fallback(TuneStatus::not_configured, nan);
  }
  if (!is_finite(kj_a_per_rpm) || !(kj_a_per_rpm > Scalar{0})) {
    return fallback(TuneStatus::invalid_estimate, nan);
  }
  // The bounds keep every product below finite in float, whatever the estimate.
  if (kj_a_per_rpm < kMinKjAPerRpm || kj_a_per_rpm > kMaxKjAPerRpm) {
    return fallback(TuneStatus::invalid_estimate, nan);
  }
  const Scalar loop_gain_a_per_rpm = config_.speed_loop_gain * kj_a_per_rpm;
  const Scalar loop_gain_pu = loop_gain_a_per_rpm * config_.speed_base_rpm / config_.current_base_a;
  if (!(loop_gain_pu >= kMinLoopGainPu) || !(loop_gain_pu <= kMaxLoopGainPu)) {
    return fallback(TuneStatus::invalid_estimate, nan);
  }
  const Scalar weight =
      max(config_.min_weight, config_.control_weight / (loop_gain_pu * loop_gain_pu));
  // Position in the table, linear in log w. w = 0 (r = 0) sits at the low end.
  const Scalar position = weight > Scalar{0} ? (log(weight) - detail::log_weight_min<Scalar>()) /
                                                   detail::log_weight_step<Scalar>()
                                             : Scalar{-1};
  const auto last_index = static_cast<Scalar>(kTableSize - 1);
  const bool extrapolated = position < Scalar{0} || position > last_index;
  const Scalar clamped = clamp(position, Scalar{0}, last_index);
  const int lower = min(static_cast<int>(clamped), kTableSize - 2);
  const Scalar fraction = clamped - static_cast<Scalar>(lower);
  const PidCoefficients<Scalar>& a = table_[lower];
  const PidCoefficients<Scalar>& b = table_[lower + 1];
  const PidCoefficients<Scalar> start{a.p0 + fraction * (b.p0 - a.p0),
                                      a.p1 + fraction * (b.p1 - a.p1),
                                      a.p2 + fraction * (b.p2 - a.p2)};
  const RefinementProblem<Scalar> problem{model_, weight, config_.horizon_samples,
                                          config_.max_pole_radius};
  auto refined = refine_gains(problem, start, config_.refine_iterations);
  if (!is_finite(refined.cost)) {
    // The blend of two stable neighbours was not stable: fall back on the nearer one.
    const int nearest = fraction < Scalar{0.5} ? lower : lower + 1;
    refined = refine_gains(problem, table_[nearest], config_.refine_iterations);
  }
  if (!is_finite(refined.cost)) {
    return fallback(TuneStatus::kept_last_stable, weight);
  }
  const PidCoefficients<Scalar> coefficients =
      refined.normalised.scaled(Scalar{1} / loop_gain_a_per_rpm);
  if (!coefficients.finite()) {
    return fallback(TuneStatus::kept_last_stable, weight);
  }
  last_stable_ = coefficients;
  return {coefficients, refined.cost, weight,
          extrapolated ? TuneStatus::extrapolated : TuneStatus::ok};
}

extern template class SelfTuner<float>;

}  // namespace control
