#pragma once
// Thrust per unit mass flow: the paper's constant jet velocity, or a nozzle of fixed design exit
// pressure whose thrust gains a pressure term as the ambient pressure falls.

#include <string>

#include "apogee/models/nozzle.hpp"

namespace apogee {

//! Effective exhaust velocity c = thrust / mass flow as a function of the ambient pressure.
class Thrust {
 public:
  virtual ~Thrust() = default;
  //! Effective exhaust velocity (m/s) at ambient pressure `ambient_Pa`.
  virtual double exhaust_velocity(double ambient_Pa) const = 0;
  virtual bool is_constant() const = 0;
  virtual std::string description() const = 0;
};

//! The paper's jet: a constant exhaust velocity v_j whatever the ambient pressure.
class ConstantJet final : public Thrust {
 public:
  explicit ConstantJet(double v_j_m_s) : v_j_(v_j_m_s) {}
  double exhaust_velocity(double /*ambient_Pa*/) const override { return v_j_; }
  bool is_constant() const override { return true; }
  std::string description() const override;

 private:
  double v_j_;
};

//! Isentropic exit state of a calorically perfect gas expanded from the chamber to p_e.
struct NozzleExit {
  double pressure_Pa;    //!< p_e
  double temperature_K;  //!< T_e = T_c (p_e / p_c)^((gamma - 1) / gamma)
  double density_kg_m3;  //!< rho_e = p_e / (R T_e)
  double velocity_m_s;   //!< v_e, ideal_jet_velocity(chamber, p_e)
};
//! @throw std::invalid_argument as ideal_jet_velocity, or unless p_e > 0.
NozzleExit nozzle_exit(const ChamberState& chamber, double exit_pressure_Pa);

//! A nozzle with a fixed design exit pressure p_e (rocket thrust equation, e.g. Sutton &
//! Biblarz, Rocket Propulsion Elements, Eq. 2-14): F = mdot v_e + (p_e - p_a) A_e, so per unit
//! mass flow, with mdot = rho_e v_e A_e,
//! \f[ c(p_a) = v_e + \frac{p_e - p_a}{\rho_e v_e} \f]
//! For a throttled burn the exit state is held at its design value (the chamber pressure is
//! assumed to stay at its design value while the throat area changes): c depends on p_a only.
//! Flow separation of a strongly over-expanded nozzle is not modelled.
class DesignExitNozzle final : public Thrust {
 public:
  DesignExitNozzle(const ChamberState& chamber, double exit_pressure_Pa);
  double exhaust_velocity(double ambient_Pa) const override;
  bool is_constant() const override { return false; }
  std::string description() const override;
  const NozzleExit& exit() const { return exit_; }

 private:
  NozzleExit exit_;
};

}  // namespace apogee
