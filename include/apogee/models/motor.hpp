#pragma once
// A solid motor given by its thrust curve (docs/reference/motors.md; docs/theory/motors.md): thrust
// linear between the rows of the curve and zero after the last one, the mass flow proportional to
// the thrust (a constant effective exhaust velocity c = total impulse / propellant mass, the
// convention of OpenRocket and RocketPy), and the curve stretched in time by a time scale s:
//   T_s(t) = T(t / s) / s,
// which keeps the total impulse and the shape (the grain burning s times slower).

#include <optional>
#include <string>
#include <vector>

#include "apogee/models/thrust.hpp"

namespace apogee {

//! What is wrong with a thrust curve's rows, or nothing: at least 2 rows, equal lengths, finite
//! values, times >= 0 and strictly increasing, thrust >= 0, a positive total impulse. `row`
//! receives the offending row (0-based, of the rows given).
std::optional<std::string> thrust_curve_problem(const std::vector<double>& time_s,
                                                const std::vector<double>& thrust_N,
                                                std::size_t* row = nullptr);

//! Thrust against time, linear between rows, zero after the last row. A curve that does not
//! start at t = 0 starts at zero thrust at t = 0 (a row (0, 0) is put in front).
class ThrustCurve {
 public:
  //! @throw std::invalid_argument with thrust_curve_problem's message.
  ThrustCurve(std::vector<double> time_s, std::vector<double> thrust_N);
  //! T(t) (N); 0 for t < 0 and t > burn_time_s().
  double thrust(double t_s) const;
  //! The impulse delivered by time t, the integral of T from 0 to t (N s), exact for the
  //! piecewise-linear curve.
  double impulse(double t_s) const;
  double total_impulse_Ns() const { return cumulative_.back(); }
  double burn_time_s() const { return time_.back(); }
  double peak_thrust_N() const;
  //! The rows, with the (0, 0) row put in front when the curve starts later.
  const std::vector<double>& times() const { return time_; }
  const std::vector<double>& thrusts() const { return thrust_; }

 private:
  std::vector<double> time_, thrust_;
  std::vector<double> cumulative_;  // impulse at each row
};

//! A motor: its curve, its masses and its name. The propellant burns in proportion to the
//! impulse, so the mass flow is T / c with c = total impulse / propellant mass.
struct Motor {
  std::string name;  //!< designation (RASP header), or the file name
  ThrustCurve curve;
  double propellant_mass_kg = 0;  //!< > 0
  double total_mass_kg = 0;       //!< loaded motor, > propellant_mass_kg
  std::string file;               //!< the file it was read from, as messages name it; or empty
  double empty_mass_kg() const { return total_mass_kg - propellant_mass_kg; }
  //! c = I / m_p (m/s).
  double exhaust_velocity_m_s() const { return curve.total_impulse_Ns() / propellant_mass_kg; }
  //! The motor's propellant mass left at time t of the curve stretched by `time_scale` (kg).
  double propellant_left_kg(double t_s, double time_scale = 1.0) const;
};

//! The exhaust velocity of a flight on a motor: its constant c, described as the motor's.
class MotorExhaust final : public Thrust {
 public:
  explicit MotorExhaust(const Motor& motor);
  double exhaust_velocity(double /*ambient_Pa*/) const override { return c_; }
  bool is_constant() const override { return true; }
  std::string description() const override { return description_; }

 private:
  double c_;
  std::string description_;
};

}  // namespace apogee
