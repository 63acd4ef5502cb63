#pragma once
// Flight after burnout (paper section 2.3): no thrust, constant mass m_r.

namespace apogee {

//! Closed-form coast of Eqs. 14-16 from burnout speed v_r > 0 with k_r = K / m_r >= 0.
class Coast {
 public:
  Coast(double k_r, double g, double v_r);
  //! Height gained from burnout to apogee, Eq. 16 (m); v_r^2 / (2 g) when k_r = 0.
  double height() const;
  //! Time from burnout to apogee, J_r / sqrt(g k_r) with J_r of Eq. 15b (corrected: v_r outside
  //! the root, docs/theory/derivation.md §6) (s); v_r / g when k_r = 0.
  double time_to_apogee() const;
  //! Velocity a time `tau` (s) after burnout, Eq. 15a (m/s), for 0 <= tau <= time_to_apogee().
  double velocity(double tau) const;
  //! Height gained a time `tau` after burnout (m): integral of Eq. 15a,
  //! ln(cos(J_r - sqrt(g k_r) tau) / cos J_r) / k_r.
  double height_at(double tau) const;

 private:
  double k_r_, g_, v_r_;
};

}  // namespace apogee
