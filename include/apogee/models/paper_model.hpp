#pragma once
// The paper's flight model: vertical ascent through air of constant density under constant
// gravity, with a constant jet speed (Eq. 1a):  m dv/dt = mdot v_j - K v^2 - m g.

namespace apogee {

//! Constants of Eq. 1a for one case, SI units, positive magnitudes (see glossary.hpp).
struct PaperModel {
  double m_o;  //!< launch mass (kg)
  double m_r;  //!< burnout (dry) mass (kg)
  double v_j;  //!< jet speed (m/s), > 0
  double K;    //!< drag constant Cd rho S / 2 (kg/m), >= 0
  double g;    //!< gravitational acceleration (m/s^2), > 0

  double propellant_mass() const { return m_o - m_r; }  //!< m_p (Eq. 29b, kg)
  double mass_ratio() const { return m_o / m_r; }       //!< r (Eq. 29a)
  double k_r() const { return K / m_r; }                //!< Eq. 14c (1/m)
  //! Velocity of an impulsive burn without drag or gravity, v_j ln r (m/s): no burn does better.
  double ideal_delta_v() const;
};

//! Cross-section of a body of diameter d, pi d^2 / 4 (m^2).
double cross_section_area(double diameter_m);

//! Drag constant K = Cd rho S / 2 (Eq. 1b, kg/m).
double drag_constant(double drag_coefficient, double density_kg_m3, double diameter_m);

//! Burnout state of a burn: what the coast starts from.
struct BurnoutState {
  double t_r;  //!< burn time (s)
  double v_r;  //!< burnout velocity (m/s)
  double h_r;  //!< burnout altitude (m)
};

}  // namespace apogee
