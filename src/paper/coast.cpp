// The coast after burnout in closed form (coast.hpp, paper section 2.3): its height, time to
// apogee and state against time, continuous at zero drag (k_r = 0).

#include "apogee/paper/coast.hpp"

#include <cmath>

namespace apogee {
namespace {
// log1p(x)/x and atan(y)/y, continuous at 0 so that k_r = 0 gives the drag-free coast.
double log1p_over_x(double x) {
  return x < 1e-12 ? 1.0 - 0.5 * x : std::log1p(x) / x;
}
double atan_over_y(double y) {
  return y < 1e-8 ? 1.0 - y * y / 3.0 : std::atan(y) / y;
}
}  // namespace

Coast::Coast(double k_r, double g, double v_r) : k_r_(k_r), g_(g), v_r_(v_r) {}

double Coast::height() const {
  // Eq. 16: h_s = ln((k_r v_r^2 + g)/g) / (2 k_r) = v_r^2/(2g) * log1p(x)/x, x = k_r v_r^2/g.
  const double x = k_r_ * v_r_ * v_r_ / g_;
  return v_r_ * v_r_ / (2.0 * g_) * log1p_over_x(x);
}

double Coast::time_to_apogee() const {
  // Eq. 15a at v = 0: t - t_r = J_r / sqrt(g k_r), J_r = atan(sqrt(k_r/g) v_r)  (Eq. 15b).
  const double y = std::sqrt(k_r_ / g_) * v_r_;
  return v_r_ / g_ * atan_over_y(y);
}

double Coast::velocity(double tau) const {
  if (k_r_ == 0.0) {
    return v_r_ - g_ * tau;
  }
  const double root = std::sqrt(g_ * k_r_);
  const double J_r = std::atan(std::sqrt(k_r_ / g_) * v_r_);  // Eq. 15b
  return std::sqrt(g_ / k_r_) * std::tan(J_r - root * tau);   // Eq. 15a
}

double Coast::height_at(double tau) const {
  if (k_r_ == 0.0) {
    return v_r_ * tau - 0.5 * g_ * tau * tau;
  }
  const double root = std::sqrt(g_ * k_r_);
  const double J_r = std::atan(std::sqrt(k_r_ / g_) * v_r_);
  return std::log(std::cos(J_r - root * tau) / std::cos(J_r)) / k_r_;
}

}  // namespace apogee
