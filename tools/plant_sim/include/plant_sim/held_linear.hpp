// A factor given at points along one coordinate (the log's hardness profile along it, the
// radial hardness across the stem): linear between the points, held beyond the ends.
#pragma once

#include <cstddef>
#include <vector>

namespace plant_sim {

// `at` is the points' coordinate; each point has a `factor`. 1 without points.
template <typename Point>
double held_linear(const std::vector<Point>& p, double Point::*at, double x) {
  if (p.empty()) {
    return 1.0;
  }
  if (x <= p.front().*at) {
    return p.front().factor;
  }
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (x <= p[i].*at) {
      const double t = (x - p[i - 1].*at) / (p[i].*at - p[i - 1].*at);
      return p[i - 1].factor + t * (p[i].factor - p[i - 1].factor);
    }
  }
  return p.back().factor;
}

}  // namespace plant_sim
