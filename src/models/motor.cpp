// A solid motor's thrust curve (motor.hpp): the curve's checks, thrust and impulse at a time,
// its peak, the propellant left, and the motor's constant exhaust velocity as a thrust model.

#include "apogee/models/motor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "apogee/core/units.hpp"

namespace apogee {

std::optional<std::string> thrust_curve_problem(const std::vector<double>& time_s,
                                                const std::vector<double>& thrust_N,
                                                std::size_t* row) {
  auto fail = [&](std::size_t i, std::string why) {
    if (row)
      *row = i;
    return std::optional<std::string>(std::move(why));
  };
  if (time_s.size() != thrust_N.size()) {
    return fail(std::min(time_s.size(), thrust_N.size()), "every row needs a time and a thrust");
  }
  if (time_s.size() < 2) {
    return fail(0, fmt::format("a thrust curve needs at least 2 rows, got {}", time_s.size()));
  }
  double impulse = 0.0;
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i]) || time_s[i] < 0.0) {
      return fail(i, "times must be finite and >= 0");
    }
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      return fail(i, "times must be strictly increasing");
    }
    if (!std::isfinite(thrust_N[i]) || thrust_N[i] < 0.0) {
      return fail(i, "thrust must be finite and >= 0");
    }
    if (i > 0) {
      impulse += 0.5 * (thrust_N[i] + thrust_N[i - 1]) * (time_s[i] - time_s[i - 1]);
    }
  }
  impulse += 0.5 * thrust_N.front() * time_s.front();  // the ramp from (0, 0)
  if (!(impulse > 0.0) || !std::isfinite(impulse)) {
    return fail(time_s.size() - 1, "the total impulse must be > 0 and finite");
  }
  return std::nullopt;
}

ThrustCurve::ThrustCurve(std::vector<double> time_s, std::vector<double> thrust_N)
    : time_(std::move(time_s)), thrust_(std::move(thrust_N)) {
  if (auto problem = thrust_curve_problem(time_, thrust_)) {
    throw std::invalid_argument("ThrustCurve: " + *problem);
  }
  if (time_.front() > 0.0) {  // zero thrust at t = 0, linear to the first row
    time_.insert(time_.begin(), 0.0);
    thrust_.insert(thrust_.begin(), 0.0);
  }
  cumulative_.assign(time_.size(), 0.0);
  for (std::size_t i = 1; i < time_.size(); ++i) {
    cumulative_[i] =
        cumulative_[i - 1] + 0.5 * (thrust_[i] + thrust_[i - 1]) * (time_[i] - time_[i - 1]);
  }
}

double ThrustCurve::thrust(double t_s) const {
  if (!(t_s >= time_.front()) || t_s > time_.back()) {
    return 0.0;
  }
  if (t_s == time_.back()) {
    return thrust_.back();
  }
  const auto i = static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), t_s) -
                                          time_.begin());  // time_[i - 1] <= t < time_[i]
  const double w = (t_s - time_[i - 1]) / (time_[i] - time_[i - 1]);
  return thrust_[i - 1] + w * (thrust_[i] - thrust_[i - 1]);
}

double ThrustCurve::impulse(double t_s) const {
  if (!(t_s > 0.0)) {
    return 0.0;
  }
  if (t_s >= time_.back()) {
    return cumulative_.back();
  }
  const auto i = static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), t_s) -
                                          time_.begin());  // time_[i - 1] <= t < time_[i]
  const double dt = t_s - time_[i - 1];
  return cumulative_[i - 1] + 0.5 * (thrust_[i - 1] + thrust(t_s)) * dt;  // trapezoid: exact
}

double ThrustCurve::peak_thrust_N() const {
  return *std::max_element(thrust_.begin(), thrust_.end());
}

double Motor::propellant_left_kg(double t_s, double time_scale) const {
  // The stretched curve delivers I(t / s) by time t: the same impulse, later.
  return propellant_mass_kg * (1.0 - curve.impulse(t_s / time_scale) / curve.total_impulse_Ns());
}

MotorExhaust::MotorExhaust(const Motor& motor)
    : c_(motor.exhaust_velocity_m_s()),
      description_(fmt::format(
          "motor {}: thrust curve of {} rows, total impulse {:.6g} N s over {:.6g} s; exhaust "
          "velocity c = impulse / propellant = {:.6g} m/s (Isp {:.4g} s), for every strategy",
          motor.name, motor.curve.times().size(), motor.curve.total_impulse_Ns(),
          motor.curve.burn_time_s(), c_, c_ / units::kStandardGravity)) {}

}  // namespace apogee
