// The K_j estimator: its batch start and RLS against Eigen, and its safeguards.
#include "identification/kj_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "load_plant.hpp"

namespace {

using identification::EstimatorFault;
using identification::EstimatorPhase;
using identification::EstimatorStatus;
using identification::Excitation;
using identification::KjEstimator;
using identification::KjEstimatorConfig;
using identification::LoadSample;
using identification::ModelForm;

constexpr Excitation kCutting{true, false};
constexpr double kEntryRpm = 136.0;  // 8 m/min at 0.098 cm/s per rpm

struct Sample {
  double current_a;
  double speed_rpm;
};

// A cut from the blade entering: entry at constant speed, then a varying feed.
std::vector<Sample> random_cut(unsigned seed, std::size_t length, double noise_a) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> speed(300.0, 900.0);
  saw::test::FirstOrderLoadPlant plant(0.03, noise_a, seed);
  std::vector<Sample> out;
  double n = kEntryRpm;
  for (std::size_t k = 0; k < length; ++k) {
    if (k > 10) {
      n = speed(rng);
      plant.set_kj(0.03 * (1.0 + 0.3 * std::sin(0.05 * static_cast<double>(k))));
    }
    out.push_back({plant.advance(n), n});
  }
  return out;
}

template <typename Scalar>
LoadSample<Scalar> as_sample(const Sample& s) {
  return {static_cast<Scalar>(s.current_a), static_cast<Scalar>(s.speed_rpm)};
}

// Rows (phi, y) of the zero-order-hold model from consecutive samples, as doubles.
struct Rows {
  Eigen::VectorXd phi;
  Eigen::VectorXd y;
};

template <typename Scalar>
Rows zoh_rows(const std::vector<Sample>& s, std::size_t last) {
  const double a = std::exp(-0.04 / 0.15);
  Rows r{Eigen::VectorXd(static_cast<Eigen::Index>(last)),
         Eigen::VectorXd(static_cast<Eigen::Index>(last))};
  for (std::size_t k = 1; k <= last; ++k) {
    const auto i = static_cast<Eigen::Index>(k - 1);
    const auto current = static_cast<double>(static_cast<Scalar>(s[k].current_a));
    const auto previous_current = static_cast<double>(static_cast<Scalar>(s[k - 1].current_a));
    r.phi(i) = (1.0 - a) * static_cast<double>(static_cast<Scalar>(s[k - 1].speed_rpm));
    r.y(i) = current - a * previous_current;
  }
  return r;
}

template <typename Scalar>
class KjEstimatorAgainstEigen : public testing::Test {};
using Scalars = testing::Types<float, double>;
TYPED_TEST_SUITE(KjEstimatorAgainstEigen, Scalars);

TYPED_TEST(KjEstimatorAgainstEigen, BatchStartIsTheLeastSquaresSolution) {
  using Scalar = TypeParam;
  const double tolerance = std::is_same_v<Scalar, float> ? 1e-5 : 1e-12;
  for (unsigned seed : {1U, 2U, 3U}) {
    const auto cut = random_cut(seed, 9, 0.3);
    KjEstimator<Scalar> estimator;
    for (std::size_t k = 0; k < 9; ++k) {
      estimator.update(as_sample<Scalar>(cut[k]), kCutting);
    }
    ASSERT_EQ(estimator.health().phase, EstimatorPhase::tracking);
    const Rows rows = zoh_rows<Scalar>(cut, 8);
    const Eigen::MatrixXd a = rows.phi;
    const double want = a.colPivHouseholderQr().solve(rows.y)(0);
    EXPECT_NEAR(estimator.kj_a_per_rpm(), want, tolerance * want);
    EXPECT_NEAR(estimator.health().covariance, 1.0 / rows.phi.squaredNorm(),
                tolerance / rows.phi.squaredNorm());
  }
}

// After the start the weights are rho^(2 (k - i)) on row i > N and rho^(2 (k - N)) on
// the N start rows alike: exponentially weighted least squares, solved by Eigen.
TYPED_TEST(KjEstimatorAgainstEigen, RecursiveEstimateIsWeightedBatchLeastSquares) {
  using Scalar = TypeParam;
  const double tolerance = std::is_same_v<Scalar, float> ? 1e-4 : 1e-9;
  constexpr double kRho = 0.6;
  constexpr std::size_t kLength = 200;
  for (unsigned seed : {4U, 5U, 6U}) {
    const auto cut = random_cut(seed, kLength + 1, 0.2);
    KjEstimatorConfig<Scalar> config;
    config.covariance_min = std::numeric_limits<Scalar>::min();  // bounds out of the way
    KjEstimator<Scalar> estimator(config);
    const Rows rows = zoh_rows<Scalar>(cut, kLength);
    double worst = 0.0;
    for (std::size_t k = 0; k <= kLength; ++k) {
      estimator.update(as_sample<Scalar>(cut[k]), kCutting);
      if (k < 8) {
        continue;
      }
      const auto n = static_cast<Eigen::Index>(k);
      Eigen::VectorXd w(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        w(i) = std::pow(kRho, static_cast<double>(n - std::max<Eigen::Index>(i + 1, 8)));
      }
      const Eigen::MatrixXd a = w.cwiseProduct(rows.phi.head(n));
      const double want = a.colPivHouseholderQr().solve(w.cwiseProduct(rows.y.head(n)))(0);
      worst =
          std::max(worst, std::abs(static_cast<double>(estimator.kj_a_per_rpm()) - want) / want);
    }
    EXPECT_LT(worst, tolerance) << "seed " << seed;
  }
}

TEST(KjEstimator, FreezesWithoutExcitationAndDoesNotCountThoseRows) {
  KjEstimator<float> estimator;
  saw::test::FirstOrderLoadPlant plant(0.03, 0.0, 1);
  const auto feed = [&](double n, Excitation e) {
    return estimator.update({static_cast<float>(plant.advance(n)), static_cast<float>(n)}, e);
  };
  EXPECT_EQ(feed(kEntryRpm, {false, false}), EstimatorStatus::frozen);  // blade not in wood
  EXPECT_EQ(feed(kEntryRpm, kCutting), EstimatorStatus::frozen);        // previous was not excited
  EXPECT_EQ(feed(kEntryRpm, {true, true}), EstimatorStatus::frozen);    // saturated
  EXPECT_EQ(feed(10.0, kCutting), EstimatorStatus::frozen);             // below 40 rpm
  EXPECT_EQ(estimator.collected_samples(), 0);
  for (int k = 0; k < 8; ++k) {
    feed(kEntryRpm, kCutting);
  }
  EXPECT_EQ(estimator.collected_samples(), 7);  // the first excited sample is history only
  feed(kEntryRpm, kCutting);
  ASSERT_EQ(estimator.health().phase, EstimatorPhase::tracking);
  EXPECT_NEAR(estimator.kj_a_per_rpm(), 0.03F, 0.03F * 1e-4F);
  const float kj = estimator.kj_a_per_rpm();
  const float p = estimator.health().covariance;
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(feed(0.0, {false, false}), EstimatorStatus::frozen);
  }
  EXPECT_EQ(estimator.kj_a_per_rpm(), kj);
  EXPECT_EQ(estimator.health().covariance, p);
}

TEST(KjEstimator, RejectsBadSamplesAndKeepsTheLastGoodEstimate) {
  KjEstimator<float> estimator;
  saw::test::FirstOrderLoadPlant plant(0.03, 0.0, 1);
  for (int k = 0; k < 20; ++k) {
    estimator.update({static_cast<float>(plant.advance(500.0)), 500.0F}, kCutting);
  }
  const float good = estimator.kj_a_per_rpm();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const struct {
    LoadSample<float> sample;
    EstimatorFault fault;
  } cases[] = {
      {{nan, 500.0F}, EstimatorFault::non_finite_input},
      {{15.0F, inf}, EstimatorFault::non_finite_input},
      {{250.0F, 500.0F}, EstimatorFault::input_out_of_range},
      {{15.0F, -5000.0F}, EstimatorFault::input_out_of_range},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(estimator.update(c.sample, kCutting), EstimatorStatus::rejected);
    EXPECT_EQ(estimator.health().last_fault, c.fault);
    EXPECT_EQ(estimator.kj_a_per_rpm(), good);
    // The rejected sample is not used as history: the next good one only restarts it.
    EXPECT_EQ(estimator.update({static_cast<float>(plant.advance(500.0)), 500.0F}, kCutting),
              EstimatorStatus::frozen);
  }
  EXPECT_EQ(estimator.health().rejected, 4U);
  EXPECT_EQ(estimator.update({static_cast<float>(plant.advance(500.0)), 500.0F}, kCutting),
            EstimatorStatus::ok);
  EXPECT_EQ(estimator.health().consecutive_rejected, 0U);
}

TEST(KjEstimator, ANonPositiveEstimateIsRejectedAndAnImplausibleOneClamped) {
  KjEstimator<double> estimator;
  // The current halves every sample while the feed is on, faster than the saw wheels
  // can slow down: least squares would say K_j < 0.
  for (int k = 0; k < 9; ++k) {
    estimator.update({20.0 * std::pow(0.5, k), 300.0}, kCutting);
  }
  EXPECT_EQ(estimator.health().status, EstimatorStatus::rejected);
  EXPECT_EQ(estimator.health().last_fault, EstimatorFault::non_positive_estimate);
  EXPECT_EQ(estimator.health().phase, EstimatorPhase::collecting);
  EXPECT_EQ(estimator.kj_a_per_rpm(), estimator.config().kj_initial_a_per_rpm);

  KjEstimator<double> heavy;
  saw::test::FirstOrderLoadPlant plant(0.8, 0.0, 1);  // beyond kj_max = 0.5
  EstimatorStatus status = EstimatorStatus::ok;
  for (int k = 0; k < 9; ++k) {
    status = heavy.update({plant.advance(60.0), 60.0}, kCutting);
  }
  EXPECT_EQ(status, EstimatorStatus::clamped);
  EXPECT_EQ(heavy.kj_a_per_rpm(), 0.5);
  EXPECT_EQ(heavy.health().clamped, 1U);
}

TEST(KjEstimator, PaperLiteralFormIsTwentyEightTimesTooSmall) {
  KjEstimatorConfig<double> literal_config;
  literal_config.form = ModelForm::paper_literal;
  literal_config.kj_min_a_per_rpm = 1e-4;  // let the erratum show instead of clamping it
  KjEstimator<double> literal(literal_config);
  KjEstimator<double> zoh;
  saw::test::FirstOrderLoadPlant plant(0.0263, 0.0, 1);  // the paper's 22 cm log
  std::vector<Sample> samples;
  for (int k = 0; k < 60; ++k) {
    const double n = k < 20 ? kEntryRpm : 680.0;  // entry, then 40 m/min
    samples.push_back({plant.advance(n), n});
    literal.update({samples.back().current_a, n}, kCutting);
    zoh.update({samples.back().current_a, n}, kCutting);
  }
  EXPECT_NEAR(zoh.kj_a_per_rpm(), 0.0263, 1e-9);
  const double ratio = 0.0263 / literal.kj_a_per_rpm();
  const double a = std::exp(-0.04 / 0.15);
  EXPECT_NEAR(ratio, 1.0 / ((1.0 - a) * 0.15), 0.05);  // 28.5 at steady feed
  // And it is the paper's own arithmetic: eq. 5 and 6 on the first eight rows.
  double num = 0.0;
  double den = 0.0;
  for (std::size_t k = 1; k <= 8; ++k) {
    num += (samples[k].current_a - a * samples[k - 1].current_a) * samples[k].speed_rpm;
    den += samples[k].speed_rpm * samples[k].speed_rpm;
  }
  KjEstimator<double> start_only(literal_config);
  for (std::size_t k = 0; k <= 8; ++k) {
    start_only.update({samples[k].current_a, samples[k].speed_rpm}, kCutting);
  }
  EXPECT_NEAR(start_only.kj_a_per_rpm(), num / den * 0.15, 1e-12);
}

TEST(KjEstimator, InvalidConfigurationRefusesEveryUpdate) {
  KjEstimatorConfig<float> bad;
  bad.forgetting_factor = 1.5F;
  KjEstimator<float> estimator(bad);
  EXPECT_EQ(estimator.config_error(),
            identification::EstimatorConfigError::invalid_forgetting_factor);
  EXPECT_EQ(estimator.update({10.0F, 500.0F}, kCutting), EstimatorStatus::rejected);
  EXPECT_EQ(estimator.health().last_fault, EstimatorFault::invalid_config);
  const auto error_with = [](auto change) {
    KjEstimatorConfig<float> c;
    change(c);
    return KjEstimator<float>::validate(c);
  };
  using E = identification::EstimatorConfigError;
  using C = KjEstimatorConfig<float>;
  EXPECT_EQ(error_with([](C& c) { c.load_time_constant_s = 0.0F; }), E::invalid_timing);
  EXPECT_EQ(error_with([](C& c) { c.initial_samples = 0; }), E::invalid_initial_samples);
  EXPECT_EQ(error_with([](C& c) { c.covariance_max = c.covariance_min; }),
            E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](C& c) { c.covariance_max = 1e9F; }), E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](C& c) { c.kj_initial_a_per_rpm = 1.0F; }), E::invalid_kj_range);
  EXPECT_EQ(error_with([](C& c) { c.kj_max_a_per_rpm = 1e30F; }), E::invalid_kj_range);
  EXPECT_EQ(error_with([](C& c) { c.forgetting_factor = 1e-20F; }), E::invalid_forgetting_factor);
  EXPECT_EQ(error_with([](C& c) { c.min_speed_rpm = -1.0F; }), E::invalid_thresholds);
  EXPECT_EQ(error_with([](C&) {}), E::none);
}

TEST(KjEstimator, ResetStartsANewEntry) {
  KjEstimator<float> estimator;
  saw::test::FirstOrderLoadPlant plant(0.03, 0.0, 1);
  for (int k = 0; k < 20; ++k) {
    estimator.update({static_cast<float>(plant.advance(kEntryRpm)), kEntryRpm}, kCutting);
  }
  ASSERT_EQ(estimator.health().phase, EstimatorPhase::tracking);
  estimator.reset();
  EXPECT_EQ(estimator.health().phase, EstimatorPhase::collecting);
  EXPECT_EQ(estimator.kj_a_per_rpm(), estimator.config().kj_initial_a_per_rpm);
  EXPECT_EQ(estimator.collected_samples(), 0);
}

}  // namespace
