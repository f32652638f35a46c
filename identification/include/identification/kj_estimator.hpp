// On-line identification of the feed-to-load gain K_j, once per 40 ms tick.
//
// Phase 1 (collecting): one-shot least squares over the first N usable samples of the
// constant low-speed entry (paper eq. 5), K_j = sum(phi y) / sum(phi^2), P = 1/sum(phi^2).
// Phase 2 (tracking): forgetting-factor RLS from there (eq. 9-11), bounded.
//
// A sample pair (k-1, k) is used only when both samples were excited: blade in the
// wood, drive output not saturated, speed at least min_speed_rpm. Otherwise the
// estimator freezes: theta and P are left exactly as they were.
// A sample that is not finite or outside the measurable range, or an update whose
// K_j is not positive and finite, is rejected: nothing is committed, so the estimate
// stays at the last good one, and the sample is not used as the next one's history.
// A committed K_j outside [kj_min, kj_max] is clamped to the range.
#pragma once

#include <cstdint>

#include "control/numeric.hpp"
#include "identification/forgetting_rls.hpp"
#include "identification/load_model.hpp"

namespace identification {

template <Real Scalar>
struct KjEstimatorConfig {
  Scalar sample_period_s = static_cast<Scalar>(0.04);       // T
  Scalar load_time_constant_s = static_cast<Scalar>(0.15);  // T_j
  ModelForm form = ModelForm::zero_order_hold;
  int initial_samples = 8;                              // N rows of the one-shot start
  Scalar forgetting_factor = static_cast<Scalar>(0.6);  // rho: each step weighs old rows by rho
  // Bounds on P, the K_j covariance per unit noise variance [(A/rpm)^2 / A^2 = 1/rpm^2].
  // With rho = 0.6 and steady excitation P settles at (1 - rho^2) / phi^2: 2.5e-5 at
  // 40 m/min, 7e-3 at min_speed_rpm. P_max allows a dead-beat recovery.
  Scalar covariance_min = static_cast<Scalar>(1e-12);
  Scalar covariance_max = static_cast<Scalar>(1e-2);
  Scalar kj_min_a_per_rpm = static_cast<Scalar>(0.002);  // a 15 cm soft log is about 0.009
  Scalar kj_max_a_per_rpm = Scalar{0.5};                 // a 60 cm log in a hard knot is about 0.2
  Scalar kj_initial_a_per_rpm = static_cast<Scalar>(0.0359);  // before the start: 30 cm, hardness 1
  Scalar min_speed_rpm = Scalar{40};                          // entry at 8 m/min is 136 rpm
  Scalar max_abs_current_a = Scalar{100};   // |I_A| above this is not a measurement
  Scalar max_abs_speed_rpm = Scalar{2000};  // nor |n| above this (rated 1500 rpm)
};

enum class EstimatorConfigError : std::uint8_t {
  none,
  invalid_timing,
  invalid_initial_samples,
  invalid_forgetting_factor,
  invalid_covariance_bounds,
  invalid_kj_range,
  invalid_thresholds,
};

enum class EstimatorPhase : std::uint8_t { collecting, tracking };

enum class EstimatorStatus : std::uint8_t { ok, frozen, clamped, rejected };

enum class EstimatorFault : std::uint8_t {
  none,
  non_finite_input,
  input_out_of_range,
  non_finite_update,
  non_positive_estimate,
  invalid_config,
};

template <Real Scalar>
struct LoadSample {
  Scalar load_current_a;  // I_A(k): saw current minus no-load current, filtered over T
  Scalar speed_rpm;       // n over the interval ending at k (mean of the 5 ms samples)
};

struct Excitation {
  bool cutting;           // blade in the wood
  bool output_saturated;  // the speed reference or the drive is at a limit
};

template <Real Scalar>
struct EstimatorHealth {
  EstimatorStatus status = EstimatorStatus::ok;  // of the last update
  EstimatorPhase phase = EstimatorPhase::collecting;
  EstimatorFault last_fault = EstimatorFault::none;
  Scalar innovation_a = Scalar{0};  // y - phi K_j before the last committed update
  Scalar covariance = Scalar{0};    // P
  std::uint32_t updates = 0;
  std::uint32_t frozen = 0;
  std::uint32_t clamped = 0;
  std::uint32_t rejected = 0;
  std::uint32_t consecutive_rejected = 0;
  std::uint32_t covariance_bounded = 0;
};

template <Real Scalar>
class KjEstimator {
 public:
  static constexpr int kMaxInitialSamples = 64;

  explicit KjEstimator(const KjEstimatorConfig<Scalar>& config = {});

  static EstimatorConfigError validate(const KjEstimatorConfig<Scalar>& config);

  // Back to the start of a cut: collect the N entry rows again.
  void reset();

  EstimatorStatus update(const LoadSample<Scalar>& sample, const Excitation& excitation);

  // The estimate in use: the initial value until the start completes.
  Scalar kj_a_per_rpm() const { return rls_.estimate(); }
  const EstimatorHealth<Scalar>& health() const { return health_; }
  EstimatorConfigError config_error() const { return config_error_; }
  const KjEstimatorConfig<Scalar>& config() const { return config_; }
  const LoadModel<Scalar>& model() const { return model_; }
  int collected_samples() const { return batch_rows_; }

 private:
  bool excited(const LoadSample<Scalar>& sample, const Excitation& excitation) const;
  EstimatorStatus reject(EstimatorFault fault);
  EstimatorStatus accumulate_batch(Scalar regressor, Scalar output);
  EstimatorStatus track(Scalar regressor, Scalar output);
  EstimatorStatus commit_estimate(Scalar kj, Scalar covariance, Scalar innovation,
                                  bool covariance_bounded);

  KjEstimatorConfig<Scalar> config_;
  EstimatorConfigError config_error_ = EstimatorConfigError::none;
  LoadModel<Scalar> model_{};
  RlsBounds<Scalar> bounds_{};
  ForgettingRls<Scalar> rls_{};
  EstimatorHealth<Scalar> health_{};
  LoadSample<Scalar> previous_{};
  bool have_previous_ = false;
  bool previous_excited_ = false;
  int batch_rows_ = 0;
  Scalar batch_phi_y_ = Scalar{0};
  Scalar batch_phi_phi_ = Scalar{0};
};

}  // namespace identification

#include "identification/kj_estimator_impl.hpp"
