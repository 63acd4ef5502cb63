#pragma once
// Physical constants in SI units: the standard atmosphere's pressure, g_0, the gas constants, pi.

namespace apogee::units {

inline constexpr double kPascalPerAtmosphere = 101325.0;  //!< standard atmosphere (Pa)
inline constexpr double kStandardGravity = 9.80665;       //!< g_0 (m/s^2)
inline constexpr double kAirGasConstant = 287.05;  //!< specific gas constant of air (J/(kg K))
//! Molar gas constant R_u (J/(kmol K)), exact since the 2019 SI (CODATA 2018: 8.314462618
//! J/(mol K)); a gas of molar mass M (kg/kmol) has R = R_u / M.
inline constexpr double kMolarGasConstant = 8314.462618;
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace apogee::units
