#pragma once
// Gravity along a vertical ascent: the paper's constant g, or Newton's inverse-square law.

#include <string>

namespace apogee {

//! Gravitational acceleration as a function of the altitude above the launch site.
class Gravity {
 public:
  virtual ~Gravity() = default;
  //! Gravitational acceleration (m/s^2, > 0) at `h_m` metres above the launch site.
  virtual double at(double h_m) const = 0;
  virtual bool is_constant() const = 0;
  virtual std::string description() const = 0;
};

//! The paper's gravity: the same g at every altitude.
class ConstantGravity final : public Gravity {
 public:
  explicit ConstantGravity(double g_m_s2) : g_(g_m_s2) {}
  double at(double /*h_m*/) const override { return g_; }
  bool is_constant() const override { return true; }
  std::string description() const override;

 private:
  double g_;
};

//! Inverse-square gravity of a spherical planet of radius R and surface gravity g_s, seen from a
//! launch site at altitude z_L above that surface (Newton):
//! \f[ g(h) = g_s \left(\frac{R}{R + z_L + h}\right)^2 \f]
class InverseSquareGravity final : public Gravity {
 public:
  //! @throw std::invalid_argument unless g_s > 0, R > 0 and R + z_L > 0.
  InverseSquareGravity(double surface_m_s2, double radius_m, double launch_altitude_m = 0.0);
  double at(double h_m) const override;
  bool is_constant() const override { return false; }
  std::string description() const override;

 private:
  double g_s_, radius_, z_launch_;
};

}  // namespace apogee
