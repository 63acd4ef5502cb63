// The constant and exponential atmospheres (atmosphere.hpp) and the ideal gas density.

#include "apogee/models/atmosphere.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace apogee {

double ideal_gas_density(double pressure_Pa, double temperature_K, double gas_constant_J_kgK) {
  return pressure_Pa / (gas_constant_J_kgK * temperature_K);
}

std::string ConstantAtmosphere::description() const {
  return fmt::format("constant air (the paper): density {} kg/m^3 at every altitude",
                     state_.density_kg_m3);
}

ExponentialAtmosphere::ExponentialAtmosphere(AirState launch, double scale_height_m)
    : launch_(launch), scale_height_m_(scale_height_m) {
  if (!(scale_height_m > 0.0 && std::isfinite(scale_height_m) && launch.density_kg_m3 > 0.0)) {
    throw std::invalid_argument(
        "ExponentialAtmosphere: needs a scale height > 0 and a launch density > 0");
  }
}

AirState ExponentialAtmosphere::at(double h_m) const {
  // rho = rho_0 exp(-h/H), p = p_0 exp(-h/H): isothermal at the launch temperature.
  const double f = std::exp(-h_m / scale_height_m_);
  AirState s = launch_;
  s.density_kg_m3 = launch_.density_kg_m3 * f;
  s.pressure_Pa = launch_.pressure_Pa * f;
  return s;
}

std::string ExponentialAtmosphere::description() const {
  // Air given by its density alone has no temperature (nor a speed of sound): none is said.
  return fmt::format("exponential air: density {} kg/m^3 at launch, scale height {} m, {}",
                     launch_.density_kg_m3, scale_height_m_,
                     std::isfinite(launch_.temperature_K)
                         ? fmt::format("isothermal at {} K", launch_.temperature_K)
                         : std::string("isothermal (the air is given by its density: no "
                                       "temperature, no speed of sound, no Mach number)"));
}

}  // namespace apogee
