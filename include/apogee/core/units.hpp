#pragma once

namespace apogee::units {

inline constexpr double kPascalPerAtmosphere = 101325.0;  //!< standard atmosphere (Pa)
inline constexpr double kStandardGravity = 9.80665;       //!< g_0 (m/s^2)
inline constexpr double kAirGasConstant = 287.05;  //!< specific gas constant of air (J/(kg K))
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace apogee::units
