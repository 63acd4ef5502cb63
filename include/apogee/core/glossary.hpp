#pragma once
// Symbols of Lee (2012), "Optimal Conditions for Maximizing Altitude of Sounding Rocket",
// J. KSPE 16(3), and the sign convention of this code.
//
//   m_o   launch mass (kg)                     m_r   burnout (dry) mass (kg)
//   m_p   propellant mass m_o - m_r (kg)       r     mass ratio m_o / m_r        (Eq. 29)
//   v_j   jet (exhaust) speed (m/s)            K     drag constant Cd rho S / 2  (Eq. 1b, kg/m)
//   g     gravitational acceleration (m/s^2)   S     cross-section pi d^2 / 4 (m^2)
//   q     velocity parameter sqrt((mdot v_j - m g) / K)                          (Eq. 4b, m/s)
//   v_r   burnout velocity (m/s)               t_r   burn time (s)
//   h_r   altitude at burnout (m)              h_s   coast altitude gained after burnout (m)
//   k_r   K / m_r (1/m)                        phi   correction function of Eq. 11b
//
// Sign convention. The paper takes mdot = dm/dt < 0 and v_j < 0 so that mdot v_j > 0.
// This code stores both as POSITIVE magnitudes: `v_j` is the exhaust speed and `mass_flow`
// the rate at which propellant is consumed, so the thrust is mass_flow * v_j and
// m(t) = m_o - integral(mass_flow dt). Every formula below is the paper's with that substitution.
//
// Units: SI everywhere inside the library. Conversions from the spec's unit-suffixed keys
// (atm, ...) happen once, in the spec reader.
