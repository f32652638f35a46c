// The estimator in its working conditions: a knot, measurement noise, and a long soak
// with long stretches of no excitation, all on a simulated first-order load plant.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "identification/kj_estimator.hpp"
#include "load_plant.hpp"

namespace {

using identification::Excitation;
using identification::KjEstimator;
using identification::KjEstimatorConfig;

constexpr Excitation kCutting{true, false};
constexpr double kEntryRpm = 136.0;

// Feeds entry samples until the batch start is done, then returns.
template <typename Scalar>
void enter(KjEstimator<Scalar>& estimator, saw::test::FirstOrderLoadPlant& plant) {
  for (int k = 0; k < 12; ++k) {
    const double i = plant.advance(kEntryRpm);
    estimator.update({static_cast<Scalar>(i), static_cast<Scalar>(kEntryRpm)}, kCutting);
  }
  ASSERT_EQ(estimator.health().phase, identification::EstimatorPhase::tracking);
}

TEST(KjTracking, KnotStepIsTrackedWithinThreeSamples) {
  for (double feed_rpm : {300.0, 680.0, 1200.0}) {
    KjEstimator<float> estimator;
    saw::test::FirstOrderLoadPlant plant(0.0263, 0.0, 1);
    enter(estimator, plant);
    for (int k = 0; k < 50; ++k) {
      const double i = plant.advance(feed_rpm);
      estimator.update({static_cast<float>(i), static_cast<float>(feed_rpm)}, kCutting);
    }
    ASSERT_NEAR(estimator.kj_a_per_rpm(), 0.0263, 0.0263 * 1e-3);
    plant.set_kj(0.0263 * 1.8);  // the knot, at a sample instant
    for (int k = 1; k <= 3; ++k) {
      const double i = plant.advance(feed_rpm);
      estimator.update({static_cast<float>(i), static_cast<float>(feed_rpm)}, kCutting);
    }
    EXPECT_NEAR(static_cast<double>(estimator.kj_a_per_rpm()) / plant.kj(), 1.0, 0.05)
        << "feed " << feed_rpm;
  }
}

TEST(KjTracking, UnbiasedUnderMeasurementNoise) {
  for (unsigned seed : {11U, 12U, 13U}) {
    KjEstimator<float> estimator;
    saw::test::FirstOrderLoadPlant plant(0.0359, 0.2, seed);
    enter(estimator, plant);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> wobble(-80.0, 80.0);
    double sum = 0.0;
    constexpr int kSamples = 10000;
    for (int k = 0; k < kSamples; ++k) {
      const double n = 500.0 + 60.0 * std::sin(0.1 * k) + wobble(rng);
      const double i = plant.advance(n);
      estimator.update({static_cast<float>(i), static_cast<float>(n)}, kCutting);
      sum += static_cast<double>(estimator.kj_a_per_rpm());
    }
    EXPECT_NEAR(sum / kSamples / 0.0359, 1.0, 0.02) << "seed " << seed;
  }
}

// 10^6 float steps: cuts with a varying K_j, each followed by 10^5 steps without
// excitation (stopped, returning, idle, saturated). Two estimators see the same data:
// the default one, which freezes, and one whose speed threshold is so low that the
// creeping 0.01 rpm counts as excitation, so that only the bound on P stops the
// covariance from blowing up.
TEST(KjTracking, SoakWithLongStretchesWithoutExcitation) {
  KjEstimatorConfig<float> creeping_config;
  creeping_config.min_speed_rpm = 1e-3F;
  KjEstimator<float> frozen(KjEstimatorConfig<float>{});
  KjEstimator<float> creeping(creeping_config);
  // Light noise: the point here is numerical health; UnbiasedUnderMeasurementNoise
  // covers the paper's 0.2 A.
  saw::test::FirstOrderLoadPlant plant(0.03, 0.05, 99);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> log_kj(0.015, 0.07);
  constexpr long kTotalSteps = 1000000;
  constexpr long kQuietSteps = 100000;
  constexpr long kCutSteps = 10000;
  long step = 0;
  int cycle = 0;
  int worst_recovery = 0;
  bool all_finite = true;
  bool within_bounds = true;
  const auto check = [&](const KjEstimator<float>& e) {
    const auto& h = e.health();
    all_finite = all_finite && std::isfinite(e.kj_a_per_rpm()) && std::isfinite(h.covariance) &&
                 std::isfinite(h.innovation_a);
    within_bounds = within_bounds && h.covariance >= e.config().covariance_min &&
                    h.covariance <= e.config().covariance_max;
  };
  while (step < kTotalSteps) {
    // A new log: its K_j differs from the last, the estimate must follow quickly.
    plant.set_kj(log_kj(rng));
    int recovered_at[2] = {-1, -1};
    for (long k = 0; k < kCutSteps && step < kTotalSteps; ++k, ++step) {
      if (k % 2500 == 1200) {
        plant.set_kj(plant.kj() * 1.8);  // a knot
      } else if (k % 2500 == 1210) {
        plant.set_kj(plant.kj() / 1.8);
      }
      const double n = 600.0 + 200.0 * std::sin(0.01 * static_cast<double>(k));
      const double i = plant.advance(n);
      KjEstimator<float>* estimators[2] = {&frozen, &creeping};
      for (int e = 0; e < 2; ++e) {
        estimators[e]->update({static_cast<float>(i), static_cast<float>(n)}, kCutting);
        check(*estimators[e]);
        if (recovered_at[e] < 0 &&
            std::abs(static_cast<double>(estimators[e]->kj_a_per_rpm()) / plant.kj() - 1.0) <
                0.05) {
          recovered_at[e] = static_cast<int>(k);
        }
      }
    }
    if (cycle > 0) {  // the first cut starts from the batch, not from a quiet stretch
      for (int e = 0; e < 2; ++e) {
        EXPECT_GE(recovered_at[e], 0) << "cycle " << cycle;
        EXPECT_LE(recovered_at[e], 10) << "estimator " << e << ", cycle " << cycle;
        worst_recovery = std::max(worst_recovery, recovered_at[e]);
      }
    }
    // Quiet: blade out of the wood, and the kind of stillness rotates with the cycle.
    plant.set_kj(0.0);
    for (long k = 0; k < kQuietSteps && step < kTotalSteps; ++k, ++step) {
      Excitation excitation = kCutting;
      double n = 0.01;  // creeping
      switch (cycle % 3) {
        case 0:
          break;  // cutting flag on, but standing (almost) still
        case 1:
          excitation.cutting = false;  // fast return, blade out of the wood
          n = 1400.0;
          break;
        default:
          excitation.output_saturated = true;
          n = 1500.0;
          break;
      }
      const double i = plant.advance(n);
      frozen.update({static_cast<float>(i), static_cast<float>(n)}, excitation);
      creeping.update({static_cast<float>(i), static_cast<float>(n)}, excitation);
      check(frozen);
      check(creeping);
    }
    ++cycle;
  }
  EXPECT_TRUE(all_finite);
  EXPECT_TRUE(within_bounds);
  EXPECT_GT(creeping.health().covariance_bounded, 10000U);  // the bound really did the work
  EXPECT_GE(cycle, 9);
  RecordProperty("worst_recovery_samples", worst_recovery);
}

}  // namespace
