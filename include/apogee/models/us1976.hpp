#pragma once
// The U.S. Standard Atmosphere, 1976 (NOAA/NASA/USAF, NOAA-S/T 76-1562, U.S. Government
// Printing Office, Washington D.C., 1976), from -5 km to 1000 km geometric altitude.

#include <string>
#include <vector>

#include "apogee/models/atmosphere.hpp"

namespace apogee {

//! Constants of the standard (its section 1.2).
namespace us1976 {
inline constexpr double kGasConstant = 8.31432;    //!< R*, J/(mol K)
inline constexpr double kMolarMass = 28.9644e-3;   //!< M_0, sea-level air, kg/mol
inline constexpr double kG0 = 9.80665;             //!< g_0, m/s^2
inline constexpr double kEarthRadius = 6356766.0;  //!< r_0, m
inline constexpr double kMinAltitude = -5000.0;    //!< lowest geometric altitude, m
inline constexpr double kLayerTop = 86000.0;       //!< top of the layer equations, m
inline constexpr double kMaxAltitude = 1000000.0;  //!< highest geometric altitude, m
}  // namespace us1976

//! Geopotential altitude H = r_0 z / (r_0 + z) of a geometric altitude z (Eq. 18 of the
//! standard, m).
double geopotential_altitude(double z_m);

//! The air state at geometric altitude `z_m` above mean sea level, for
//! us1976::kMinAltitude <= z_m <= us1976::kMaxAltitude:
//! - below 86 km the layer equations of the standard (Eqs. 23, 33a, 33b, 42, 50): seven layers
//!   of constant molecular-scale-temperature gradient in geopotential altitude, base pressures
//!   chained from p_0 = 101325 Pa; the kinetic temperature T = T_M M / M_0 with M / M_0 of the
//!   standard's Table 8 (80-86 km, linear between its 0.5 km entries); sound speed from T_M.
//! - from 86 km to 1000 km the kinetic temperature by the standard's four closed-form segments
//!   (Eqs. 25-31), and the pressure and mean molar mass M from the standard's Table I rows
//!   (1 km steps to 91 km, 2 km to 109 (and 100 km), 1 km to 120, 5 km to 150, 10 km to 500,
//!   25 km to 1000 km): between two rows ln p is integrated from the hydrostatic equation
//!   d ln p / dz = -g M / (R* T) up from the lower row and down from the upper one (M linear
//!   between the rows) and the two are blended linearly, so the rows are met exactly and p is
//!   continuous. Error between rows: below the mismatch of the one-sided integrations at the
//!   next row, 4e-3 relative between 95 and 103 km and 3.5e-4 elsewhere (the standard's own
//!   diffusion terms are not in the hydrostatic equation of the mixture). Density
//!   rho = p M / (R* T); sound speed sqrt(1.4 R* T / M) (the standard defines none above 86 km;
//!   this is the ideal-gas value).
//! @throw PhysicsError outside [-5 km, 1000 km].
AirState us1976_air(double z_m);

//! The standard as an Atmosphere seen from a launch site at geometric altitude
//! `launch_altitude_m`: at(h) is the standard at z = launch_altitude_m + h, and above the
//! standard's 1000 km top a vacuum (pressure and density 0; the temperature and the speed of
//! sound the top's, so that the Mach number stays defined): the density there is 3.6e-15
//! kg/m^3 and falls on, a drag of 1e-12 g on a sounding rocket, while a flight goes on up
//! (large sounding rockets reach 1500 km) under its gravity model.
class UsStandardAtmosphere1976 final : public Atmosphere {
 public:
  //! @throw std::invalid_argument unless -5 km <= launch_altitude_m < 1000 km.
  explicit UsStandardAtmosphere1976(double launch_altitude_m = 0.0);
  //! @throw PhysicsError when launch altitude + h is below -5 km.
  AirState at(double h_m) const override;
  bool is_constant() const override { return false; }
  std::string description() const override;
  double min_altitude_m() const override { return us1976::kMinAltitude - launch_altitude_m_; }
  //! Where the standard ends and the vacuum begins, above the launch site (m); the model itself
  //! has no top (max_altitude_m is Atmosphere's).
  double top_m() const { return us1976::kMaxAltitude - launch_altitude_m_; }
  //! The layers' bases (6 below 86 km), the rows of Table 8 (80-86 km) and of Table I above
  //! 86 km (M linear between them; the last, 1000 km, the step to the vacuum), as altitudes
  //! above the launch site.
  std::vector<double> kinks() const override;
  double launch_altitude_m() const { return launch_altitude_m_; }

 private:
  double launch_altitude_m_;
};

}  // namespace apogee
