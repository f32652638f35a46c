// A first-order saw-load plant for the identification tests: T_j dI_A/dt + I_A = K_j n,
// integrated exactly over 1 ms sub-steps with the speed held over each 40 ms sample, and
// Gaussian measurement noise on the sampled current.
#pragma once

#include <cmath>
#include <random>

namespace saw::test {

class FirstOrderLoadPlant {
 public:
  FirstOrderLoadPlant(double kj_a_per_rpm, double noise_a, unsigned seed,
                      double load_time_constant_s = 0.15)
      : kj_(kj_a_per_rpm),
        tau_(load_time_constant_s),
        noise_(0.0, noise_a),
        rng_(seed),
        noisy_(noise_a > 0.0) {}

  void set_kj(double kj_a_per_rpm) { kj_ = kj_a_per_rpm; }
  double kj() const { return kj_; }
  double true_current_a() const { return current_a_; }

  // Holds speed_rpm for one 40 ms sample and returns the measured current at its end.
  double advance(double speed_rpm, double period_s = 0.04) {
    constexpr double kSubStepS = 1e-3;
    const int steps = static_cast<int>(std::lround(period_s / kSubStepS));
    const double decay = std::exp(-kSubStepS / tau_);
    for (int i = 0; i < steps; ++i) {
      current_a_ = kj_ * speed_rpm + (current_a_ - kj_ * speed_rpm) * decay;
    }
    return current_a_ + (noisy_ ? noise_(rng_) : 0.0);
  }

 private:
  double kj_;
  double tau_;
  double current_a_ = 0.0;
  std::normal_distribution<double> noise_;
  std::mt19937 rng_;
  bool noisy_;
};

}  // namespace saw::test
