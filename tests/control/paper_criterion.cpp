#include "paper_criterion.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

namespace saw::test {
namespace {

constexpr double kDivergedCost = 1e30;
constexpr double kDivergedValue = 1e12;

Eigen::VectorXd multiply(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(a.size() + b.size() - 1);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    c.segment(i, b.size()) += a(i) * b;
  }
  return c;
}

Eigen::VectorXd add(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(std::max(a.size(), b.size()));
  c.head(a.size()) += a;
  c.head(b.size()) += b;
  return c;
}

// y = (num / den) x from rest; false if |y| passes kDivergedValue.
bool filter(const Eigen::VectorXd& num, const Eigen::VectorXd& den, const Eigen::VectorXd& x,
            Eigen::VectorXd& y) {
  y = Eigen::VectorXd::Zero(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    double acc = 0.0;
    for (Eigen::Index i = 0; i < num.size() && i <= k; ++i) {
      acc += num(i) * x(k - i);
    }
    for (Eigen::Index i = 1; i < den.size() && i <= k; ++i) {
      acc -= den(i) * y(k - i);
    }
    y(k) = acc / den(0);
    if (!(std::abs(y(k)) < kDivergedValue)) {
      return false;
    }
  }
  return true;
}

struct Polynomials {
  Eigen::VectorXd aq;   // A (1 - q^-1)
  Eigen::VectorXd den;  // A (1 - q^-1) + q^-1 B P
  Eigen::VectorXd p;
};

Polynomials closed_loop(const control::TuningModel<double>& m, const Coefficients& p,
                        const CriterionSetup& s) {
  const double gain = s.speed_loop_gain * s.kj_a_per_rpm;
  Eigen::VectorXd a(3), q(2), delayed_b(3), pp(3);
  a << 1.0, m.a1, m.a2;
  q << 1.0, -1.0;
  delayed_b << 0.0, gain * m.b0, gain * m.b1;
  pp << p[0], p[1], p[2];
  Polynomials out;
  out.aq = multiply(a, q);
  out.den = add(out.aq, multiply(delayed_b, pp));
  out.p = pp;
  return out;
}

}  // namespace

double paper_cost(const control::TuningModel<double>& m, const Coefficients& p,
                  const CriterionSetup& s) {
  const Polynomials poly = closed_loop(m, p, s);
  const Eigen::VectorXd step = Eigen::VectorXd::Constant(s.horizon + 1, s.current_base_a);
  Eigen::VectorXd e;
  Eigen::VectorXd du;
  if (!filter(poly.aq, poly.den, step, e) || !filter(multiply(poly.aq, poly.p), poly.den, step, du)) {
    return kDivergedCost;
  }
  return (e / s.current_base_a).squaredNorm() +
         s.control_weight * (du / s.speed_base_rpm).squaredNorm();
}

double largest_pole_modulus(const control::TuningModel<double>& m, const Coefficients& p,
                            const CriterionSetup& s) {
  const Eigen::VectorXd den = closed_loop(m, p, s).den;
  const Eigen::Index n = den.size() - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  companion.row(0) = -den.tail(n).transpose() / den(0);
  companion.block(1, 0, n - 1, n - 1).setIdentity();
  return companion.eigenvalues().cwiseAbs().maxCoeff();
}

namespace {

Coefficients nelder_mead(const control::TuningModel<double>& m, const CriterionSetup& s,
                         Coefficients start, double step) {
  constexpr std::size_t kVertices = 4;
  std::array<Coefficients, kVertices> x;
  std::array<double, kVertices> f;
  const auto cost = [&](const Coefficients& c) { return paper_cost(m, c, s); };
  for (std::size_t i = 0; i < kVertices; ++i) {
    x[i] = start;
    if (i > 0) {
      x[i][i - 1] += step;
    }
    f[i] = cost(x[i]);
  }
  for (int iteration = 0; iteration < 20000; ++iteration) {
    std::array<std::size_t, kVertices> order = {0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    const auto xs = x;
    const auto fs = f;
    for (std::size_t i = 0; i < kVertices; ++i) {
      x[i] = xs[order[i]];
      f[i] = fs[order[i]];
    }
    if (f[3] - f[0] < 1e-15 * std::max(1.0, f[0])) {
      break;
    }
    Coefficients centroid{};
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        centroid[j] += x[i][j] / 3.0;
      }
    }
    const auto along = [&](double t) {
      Coefficients c;
      for (std::size_t j = 0; j < 3; ++j) {
        c[j] = centroid[j] + t * (x[3][j] - centroid[j]);
      }
      return c;
    };
    const Coefficients reflected = along(-1.0);
    const double fr = cost(reflected);
    if (fr < f[0]) {
      const Coefficients expanded = along(-2.0);
      const double fe = cost(expanded);
      x[3] = fe < fr ? expanded : reflected;
      f[3] = std::min(fe, fr);
    } else if (fr < f[2]) {
      x[3] = reflected;
      f[3] = fr;
    } else {
      const Coefficients contracted = along(fr < f[3] ? -0.5 : 0.5);
      const double fc = cost(contracted);
      if (fc < std::min(fr, f[3])) {
        x[3] = contracted;
        f[3] = fc;
      } else {
        for (std::size_t i = 1; i < kVertices; ++i) {
          for (std::size_t j = 0; j < 3; ++j) {
            x[i][j] = x[0][j] + 0.5 * (x[i][j] - x[0][j]);
          }
          f[i] = cost(x[i]);
        }
      }
    }
  }
  return x[static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin())];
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
