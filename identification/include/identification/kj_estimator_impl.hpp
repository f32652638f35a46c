// Definitions of KjEstimator; included by kj_estimator.hpp only.
#pragma once

#include "identification/kj_estimator.hpp"

namespace identification {

template <Real Scalar>
KjEstimator<Scalar>::KjEstimator(const KjEstimatorConfig<Scalar>& config)
    : config_(config), config_error_(validate(config)) {
  if (config_error_ != EstimatorConfigError::none) {
    // Keep a coherent default so every accessor stays meaningful; update() refuses.
    config_ = KjEstimatorConfig<Scalar>{};
  }
  model_ = make_load_model(config_.sample_period_s, config_.load_time_constant_s, config_.form);
  bounds_ = {config_.covariance_min, config_.covariance_max};
  reset();
}

template <Real Scalar>
EstimatorConfigError KjEstimator<Scalar>::validate(const KjEstimatorConfig<Scalar>& c) {
  const auto positive = [](Scalar v) { return control::is_finite(v) && v > Scalar{0}; };
  if (!control::in_time_range(c.sample_period_s) ||
      !control::in_time_range(c.load_time_constant_s)) {
    return EstimatorConfigError::invalid_timing;
  }
  if (c.initial_samples < 1 || c.initial_samples > kMaxInitialSamples) {
    return EstimatorConfigError::invalid_initial_samples;
  }
  // Below 0.1 the memory would be shorter than one sample; the paper's 0.6 is already low.
  if (!control::is_finite(c.forgetting_factor) || c.forgetting_factor < static_cast<Scalar>(0.1) ||
      c.forgetting_factor > Scalar{1}) {
    return EstimatorConfigError::invalid_forgetting_factor;
  }
  if (!positive(c.covariance_min) || !positive(c.covariance_max) ||
      !(c.covariance_min < c.covariance_max) ||
      c.covariance_max > ForgettingRls<Scalar>::kMaxCovariance) {
    return EstimatorConfigError::invalid_covariance_bounds;
  }
  // 1e3 A/rpm is far beyond any saw and keeps phi K_j finite in float.
  constexpr Scalar kMaxKj = static_cast<Scalar>(1e3);
  if (!positive(c.kj_min_a_per_rpm) || !positive(c.kj_max_a_per_rpm) ||
      !(c.kj_min_a_per_rpm < c.kj_max_a_per_rpm) || c.kj_max_a_per_rpm > kMaxKj ||
      !control::is_finite(c.kj_initial_a_per_rpm) || c.kj_initial_a_per_rpm < c.kj_min_a_per_rpm ||
      c.kj_initial_a_per_rpm > c.kj_max_a_per_rpm) {
    return EstimatorConfigError::invalid_kj_range;
  }
  // The measurable ranges are what keeps every RLS input inside its safe domain.
  constexpr Scalar kMaxRange = static_cast<Scalar>(1e5);
  if (!positive(c.min_speed_rpm) || !positive(c.max_abs_current_a) ||
      !positive(c.max_abs_speed_rpm) || !(c.min_speed_rpm < c.max_abs_speed_rpm) ||
      c.max_abs_current_a > kMaxRange || c.max_abs_speed_rpm > kMaxRange) {
    return EstimatorConfigError::invalid_thresholds;
  }
  return EstimatorConfigError::none;
}

template <Real Scalar>
void KjEstimator<Scalar>::reset() {
  rls_.initialise(config_.kj_initial_a_per_rpm, config_.covariance_max);
  health_ = {};
  health_.covariance = config_.covariance_max;
  have_previous_ = false;
  previous_excited_ = false;
  batch_rows_ = 0;
  batch_phi_y_ = Scalar{0};
  batch_phi_phi_ = Scalar{0};
}

template <Real Scalar>
bool KjEstimator<Scalar>::excited(const LoadSample<Scalar>& sample,
                                  const Excitation& excitation) const {
  return excitation.cutting && !excitation.output_saturated &&
         sample.speed_rpm >= config_.min_speed_rpm;
}

template <Real Scalar>
EstimatorStatus KjEstimator<Scalar>::reject(EstimatorFault fault) {
  health_.status = EstimatorStatus::rejected;
  health_.last_fault = fault;
  ++health_.rejected;
  ++health_.consecutive_rejected;
  return health_.status;
}

template <Real Scalar>
EstimatorStatus KjEstimator<Scalar>::update(const LoadSample<Scalar>& sample,
                                            const Excitation& excitation) {
  ++health_.updates;
  if (config_error_ != EstimatorConfigError::none) {
    return reject(EstimatorFault::invalid_config);
  }
  if (!control::is_finite(sample.load_current_a) || !control::is_finite(sample.speed_rpm)) {
    have_previous_ = false;
    return reject(EstimatorFault::non_finite_input);
  }
  if (control::abs(sample.load_current_a) > config_.max_abs_current_a ||
      control::abs(sample.speed_rpm) > config_.max_abs_speed_rpm) {
    have_previous_ = false;
    return reject(EstimatorFault::input_out_of_range);
  }
  const bool now_excited = excited(sample, excitation);
  const bool usable = have_previous_ && previous_excited_ && now_excited;
  const LoadSample<Scalar> previous = previous_;
  previous_ = sample;
  previous_excited_ = now_excited;
  have_previous_ = true;
  if (!usable) {
    health_.status = EstimatorStatus::frozen;
    ++health_.frozen;
    return health_.status;
  }
  const Scalar regressor_speed_rpm =
      model_.uses_previous_speed ? previous.speed_rpm : sample.speed_rpm;
  const Scalar regressor = model_.regressor_per_rpm * regressor_speed_rpm;
  const Scalar output = sample.load_current_a - model_.pole * previous.load_current_a;
  return health_.phase == EstimatorPhase::collecting ? accumulate_batch(regressor, output)
                                                     : track(regressor, output);
}

template <Real Scalar>
EstimatorStatus KjEstimator<Scalar>::accumulate_batch(Scalar regressor, Scalar output) {
  batch_phi_y_ += regressor * output;
  batch_phi_phi_ += regressor * regressor;
  ++batch_rows_;
  if (batch_rows_ < config_.initial_samples) {
    health_.status = EstimatorStatus::ok;
    health_.consecutive_rejected = 0;
    return health_.status;
  }
  // Every row passed the speed threshold, so sum(phi^2) >= N (phi at min_speed_rpm)^2 > 0
  // and the bounded inputs keep it finite: the division is always defined.
  const Scalar information = batch_phi_phi_;
  const Scalar correlation = batch_phi_y_;
  batch_rows_ = 0;
  batch_phi_y_ = Scalar{0};
  batch_phi_phi_ = Scalar{0};
  const Scalar kj = correlation / information;
  const Scalar covariance = Scalar{1} / information;
  const Scalar bounded = control::clamp(covariance, config_.covariance_min, config_.covariance_max);
  const EstimatorStatus status = commit_estimate(kj, bounded, Scalar{0}, bounded != covariance);
  if (status != EstimatorStatus::rejected) {
    health_.phase = EstimatorPhase::tracking;
  }
  return status;
}

template <Real Scalar>
EstimatorStatus KjEstimator<Scalar>::track(Scalar regressor, Scalar output) {
  const auto proposal = rls_.propose(regressor, output, config_.forgetting_factor, bounds_);
  if (proposal.result == RlsStepResult::rejected) {
    return reject(EstimatorFault::non_finite_update);
  }
  return commit_estimate(proposal.estimate, proposal.covariance, proposal.innovation,
                         proposal.result == RlsStepResult::covariance_bounded);
}

template <Real Scalar>
EstimatorStatus KjEstimator<Scalar>::commit_estimate(Scalar kj, Scalar covariance,
                                                     Scalar innovation, bool covariance_bounded) {
  if (!control::is_finite(kj) || !control::is_finite(covariance)) {
    return reject(EstimatorFault::non_finite_update);
  }
  if (!(kj > Scalar{0})) {
    return reject(EstimatorFault::non_positive_estimate);
  }
  const Scalar clamped = control::clamp(kj, config_.kj_min_a_per_rpm, config_.kj_max_a_per_rpm);
  rls_.commit({clamped, covariance, innovation, RlsStepResult::ok});
  health_.innovation_a = innovation;
  health_.covariance = covariance;
  health_.consecutive_rejected = 0;
  if (covariance_bounded) {
    ++health_.covariance_bounded;
  }
  if (clamped != kj) {
    ++health_.clamped;
    health_.status = EstimatorStatus::clamped;
  } else {
    health_.status = EstimatorStatus::ok;
  }
  return health_.status;
}

extern template class KjEstimator<float>;

}  // namespace identification
