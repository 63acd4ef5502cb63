#pragma once
// The atmosphere interface (the air's state against altitude above the launch site) and its two
// simple models: the paper's constant air and an exponential atmosphere.

#include <string>
#include <vector>

namespace apogee {

//! Thermodynamic state of the air at one altitude, SI units.
struct AirState {
  double temperature_K;
  double pressure_Pa;
  double density_kg_m3;
  double speed_of_sound_m_s;
};

//! Density of an ideal gas, rho = p / (R T) (kg/m^3).
double ideal_gas_density(double pressure_Pa, double temperature_K, double gas_constant_J_kgK);

//! An atmosphere model: the air state as a function of geometric altitude above the launch site.
//! The paper's solvers need `is_constant()`; altitude-dependent models plug in here.
class Atmosphere {
 public:
  virtual ~Atmosphere() = default;
  //! Air state at altitude `h_m` (m) above the launch site.
  virtual AirState at(double h_m) const = 0;
  //! True when the state does not depend on altitude (the paper's assumption).
  virtual bool is_constant() const = 0;
  //! One line naming the model and its parameters, for the output's meta block.
  virtual std::string description() const { return "atmosphere"; }
  //! Range of altitudes above the launch site where the model is defined (m).
  virtual double min_altitude_m() const { return -1e300; }
  virtual double max_altitude_m() const { return 1e300; }
  //! The altitudes above the launch site (m, ascending) where the air's state has a kink (its
  //! slope in altitude jumps: a layer's base, a table's row) or a step; none for a smooth model.
  //! Loads (dynamic pressure, drag, Mach number) have kinks there too.
  virtual std::vector<double> kinks() const { return {}; }
};

//! The paper's atmosphere: the same air at every altitude (section 1 and 3.3).
class ConstantAtmosphere final : public Atmosphere {
 public:
  explicit ConstantAtmosphere(AirState state) : state_(state) {}
  AirState at(double /*h_m*/) const override { return state_; }
  bool is_constant() const override { return true; }
  std::string description() const override;

 private:
  AirState state_;
};

//! Ratio of specific heats of air used for the speed of sound, sqrt(gamma R T) (-).
inline constexpr double kAirGamma = 1.4;

//! An exponential atmosphere: rho(h) = rho_0 exp(-h / H) and p(h) = p_0 exp(-h / H) above the
//! launch site, isothermal at the launch temperature (so the speed of sound is constant). The
//! scale height H is a free parameter; it equals R T_0 / g only for an isothermal atmosphere in
//! hydrostatic balance, which is not enforced (the launch state and H are both given).
class ExponentialAtmosphere final : public Atmosphere {
 public:
  //! @throw std::invalid_argument unless scale_height_m > 0 and the launch density > 0.
  ExponentialAtmosphere(AirState launch, double scale_height_m);
  AirState at(double h_m) const override;
  bool is_constant() const override { return false; }
  std::string description() const override;
  double scale_height_m() const { return scale_height_m_; }

 private:
  AirState launch_;
  double scale_height_m_;
};

}  // namespace apogee
