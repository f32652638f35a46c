#include "bench/preview_floor.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace bench {
namespace {

constexpr double kStepM = 1e-3;

// The largest of `v` within `half` samples either side of each.
std::vector<double> sliding_max(const std::vector<double>& v, std::size_t half) {
  std::vector<double> out(v.size(), 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t from = i > half ? i - half : 0;
    const std::size_t to = std::min(v.size() - 1, i + half);
    out[i] = *std::max_element(v.begin() + static_cast<std::ptrdiff_t>(from),
                               v.begin() + static_cast<std::ptrdiff_t>(to) + 1);
  }
  return out;
}

}  // namespace

SpeedCeiling remembered_ceiling(const plant_sim::LogProfile& log,
                                const plant_sim::LogProfile& before, const RunLimits& limits,
                                const PreviewPlan& plan, double braking_m_s2) {
  const auto samples = static_cast<std::size_t>(std::ceil(log.wood_to_m() / kStepM)) + 1;
  std::vector<double> remembered(samples, 0.0);
  for (std::size_t i = 0; i < samples; ++i) {
    remembered[i] = std::max(0.0, before.knot_excess((static_cast<double>(i) + 0.5) * kStepM));
  }
  const std::vector<double> excess =
      sliding_max(remembered, static_cast<std::size_t>(std::lround(plan.window_m / kStepM)));
  SpeedCeiling c{kStepM, std::vector<double>(samples, std::numeric_limits<double>::infinity())};
  for (std::size_t i = 0; i < samples; ++i) {
    const double x = (static_cast<double>(i) + 0.5) * kStepM;
    const double kj = log.kj_a_per_rpm(x);
    if (excess[i] > 0.0 && kj > 0.0) {
      const double clear_kj = kj / (1.0 + log.knot_excess(x));
      c.speed_m_s[i] = kFeedPerRpmMS * limits.oracle_limit_a() /
                       (clear_kj * (1.0 + plan.depth_share * excess[i]));
    }
  }
  // Braking to each bound in time: the fastest the carriage may go a step before it.
  for (std::size_t i = samples - 1; i-- > 0;) {
    const double next = c.speed_m_s[i + 1];
    if (std::isfinite(next)) {
      c.speed_m_s[i] =
          std::min(c.speed_m_s[i], std::sqrt(next * next + 2.0 * braking_m_s2 * kStepM));
    }
  }
  return c;
}

}  // namespace bench
