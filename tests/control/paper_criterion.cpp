#include "paper_criterion.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>
#include <vector>

namespace saw::test {
namespace {

constexpr double kDivergedCost = 1e30;
constexpr double kDivergedValue = 1e12;

// Polynomials in q^-1 of degree at most 7, coefficient i of q^-i. Plain arrays keep the
// reference fast enough for thousands of Nelder-Mead evaluations in a sanitizer build.
struct Polynomial {
  std::array<double, 8> c{};
  std::size_t size = 0;
};

Polynomial polynomial(std::initializer_list<double> coefficients) {
  Polynomial p;
  for (double v : coefficients) {
    p.c[p.size++] = v;
  }
  return p;
}

Polynomial multiply(const Polynomial& a, const Polynomial& b) {
  Polynomial out;
  out.size = a.size + b.size - 1;
  for (std::size_t i = 0; i < a.size; ++i) {
    for (std::size_t j = 0; j < b.size; ++j) {
      out.c[i + j] += a.c[i] * b.c[j];
    }
  }
  return out;
}

Polynomial add(const Polynomial& a, const Polynomial& b) {
  Polynomial out;
  out.size = std::max(a.size, b.size);
  for (std::size_t i = 0; i < out.size; ++i) {
    out.c[i] = (i < a.size ? a.c[i] : 0.0) + (i < b.size ? b.c[i] : 0.0);
  }
  return out;
}

// Sum of squares of y = (num / den) x for a constant x from k = 0 to horizon, from
// rest; false if |y| passes kDivergedValue.
bool step_energy(const Polynomial& num, const Polynomial& den, double x, int horizon,
                 double& energy) {
  std::vector<double> y(static_cast<std::size_t>(horizon) + 1, 0.0);
  energy = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    double acc = 0.0;
    for (std::size_t i = 0; i < num.size && i <= k; ++i) {
      acc += num.c[i] * x;
    }
    for (std::size_t i = 1; i < den.size && i <= k; ++i) {
      acc -= den.c[i] * y[k - i];
    }
    y[k] = acc / den.c[0];
    if (!(std::abs(y[k]) < kDivergedValue)) {
      return false;
    }
    energy += y[k] * y[k];
  }
  return true;
}

struct Polynomials {
  Polynomial aq;   // A (1 - q^-1)
  Polynomial den;  // A (1 - q^-1) + q^-1 B P
  Polynomial p;
};

Polynomials closed_loop(const control::TuningModel<double>& m, const Coefficients& p,
                        const CriterionSetup& s) {
  const double gain = s.speed_loop_gain * s.kj_a_per_rpm;
  const Polynomial a = polynomial({1.0, m.a1, m.a2});
  const Polynomial q = polynomial({1.0, -1.0});
  const Polynomial delayed_b = polynomial({0.0, gain * m.b0, gain * m.b1});
  Polynomials out;
  out.p = polynomial({p[0], p[1], p[2]});
  out.aq = multiply(a, q);
  out.den = add(out.aq, multiply(delayed_b, out.p));
  return out;
}

}  // namespace

double paper_cost(const control::TuningModel<double>& m, const Coefficients& p,
                  const CriterionSetup& s) {
  const Polynomials poly = closed_loop(m, p, s);
  double e_energy = 0.0;
  double du_energy = 0.0;
  if (!step_energy(poly.aq, poly.den, s.current_base_a, s.horizon, e_energy) ||
      !step_energy(multiply(poly.aq, poly.p), poly.den, s.current_base_a, s.horizon, du_energy)) {
    return kDivergedCost;
  }
  return e_energy / (s.current_base_a * s.current_base_a) +
         s.control_weight * du_energy / (s.speed_base_rpm * s.speed_base_rpm);
}

double largest_pole_modulus(const control::TuningModel<double>& m, const Coefficients& p,
                            const CriterionSetup& s) {
  const Polynomial den = closed_loop(m, p, s).den;
  const auto n = static_cast<Eigen::Index>(den.size - 1);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    companion(0, i) = -den.c[static_cast<std::size_t>(i) + 1] / den.c[0];
  }
  companion.block(1, 0, n - 1, n - 1).setIdentity();
  return companion.eigenvalues().cwiseAbs().maxCoeff();
}

namespace {

constexpr std::size_t kVertices = 4;

struct Simplex {
  std::array<Coefficients, kVertices> x{};
  std::array<double, kVertices> f{};

  void sort() {
    std::array<std::size_t, kVertices> order = {0, 1, 2, 3};
    std::sort(order.begin(), order.end(),
              [this](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    const auto xs = x;
    const auto fs = f;
    for (std::size_t i = 0; i < kVertices; ++i) {
      x[i] = xs[order[i]];
      f[i] = fs[order[i]];
    }
  }

  // The point centroid + t (worst - centroid), centroid of all but the worst vertex.
  Coefficients along(double t) const {
    Coefficients centroid{};
    for (std::size_t i = 0; i + 1 < kVertices; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        centroid[j] += x[i][j] / 3.0;
      }
    }
    Coefficients c{};
    for (std::size_t j = 0; j < 3; ++j) {
      c[j] = centroid[j] + t * (x[3][j] - centroid[j]);
    }
    return c;
  }
};

template <typename Cost>
void nelder_mead_step(Simplex& s, const Cost& cost) {
  const Coefficients reflected = s.along(-1.0);
  const double fr = cost(reflected);
  if (fr < s.f[0]) {
    const Coefficients expanded = s.along(-2.0);
    const double fe = cost(expanded);
    s.x[3] = fe < fr ? expanded : reflected;
    s.f[3] = std::min(fe, fr);
    return;
  }
  if (fr < s.f[2]) {
    s.x[3] = reflected;
    s.f[3] = fr;
    return;
  }
  const Coefficients contracted = s.along(fr < s.f[3] ? -0.5 : 0.5);
  const double fc = cost(contracted);
  if (fc < std::min(fr, s.f[3])) {
    s.x[3] = contracted;
    s.f[3] = fc;
    return;
  }
  for (std::size_t i = 1; i < kVertices; ++i) {  // shrink towards the best
    for (std::size_t j = 0; j < 3; ++j) {
      s.x[i][j] = s.x[0][j] + 0.5 * (s.x[i][j] - s.x[0][j]);
    }
    s.f[i] = cost(s.x[i]);
  }
}

Coefficients nelder_mead(const control::TuningModel<double>& m, const CriterionSetup& setup,
                         const Coefficients& start, double step) {
  const auto cost = [&](const Coefficients& c) { return paper_cost(m, c, setup); };
  Simplex s;
  for (std::size_t i = 0; i < kVertices; ++i) {
    s.x[i] = start;
    if (i > 0) {
      s.x[i][i - 1] += step;
    }
    s.f[i] = cost(s.x[i]);
  }
  for (int iteration = 0; iteration < 5000; ++iteration) {
    s.sort();
    if (s.f[3] - s.f[0] < 1e-13 * std::max(1.0, s.f[0])) {
      break;
    }
    nelder_mead_step(s, cost);
  }
  s.sort();
  return s.x[0];
}

}  // namespace

ReferenceOptimum reference_optimum(const control::TuningModel<double>& m, const CriterionSetup& s,
                                   int starts) {
  // Search in coefficients scaled by the loop gain, where the optimum is O(1).
  const double gain = s.speed_loop_gain * s.kj_a_per_rpm;
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> spread(-3.0, 3.0);
  ReferenceOptimum best{{0.0, 0.0, 0.0}, kDivergedCost};
  for (int run = 0; run < starts; ++run) {
    Coefficients start{(1.0 + spread(rng)) / gain, (-1.0 + spread(rng)) / gain, spread(rng) / gain};
    // Restart from the result once: Nelder-Mead can stall on a ridge.
    Coefficients found = nelder_mead(m, s, start, 0.5 / gain);
    found = nelder_mead(m, s, found, 0.05 / gain);
    const double cost = paper_cost(m, found, s);
    if (cost < best.cost) {
      best = {found, cost};
    }
  }
  return best;
}

}  // namespace saw::test
