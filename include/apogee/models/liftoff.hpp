#pragma once
// The one lift-off check: a rocket rises from rest only if its thrust exceeds its weight at
// launch, T(0) > m_o g(h_o). Every burn the library flies or optimises checks it here, with one
// message and one exception type.

#include <string_view>

#include "apogee/core/error.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

//! The rocket cannot lift off: its thrust does not exceed its weight at launch.
class LiftoffError : public PhysicsError {
 public:
  using PhysicsError::PhysicsError;
};

//! The rocket lifts off but falls back during the burn: its thrust drops below its weight
//! before the speed it has gained is spent (a motor burnt too slowly).
class FallBackError : public PhysicsError {
 public:
  using PhysicsError::PhysicsError;
};

//! @throw LiftoffError "<burn> gives thrust T N at lift-off, not above the weight W N" unless
//! thrust_N > weight_N (NaN fails). `burn` names the burn, e.g. "constant mass flow 5 kg/s".
void check_liftoff(double thrust_N, double weight_N, std::string_view burn);

//! check_liftoff for a constant mass flow of the paper's model, thrust mdot v_j against m_o g;
//! the burn's name is formatted only when the check fails (searches and roots build many burns).
void check_flow_liftoff(const PaperModel& model, double mass_flow);

//! The mass flow whose thrust equals the launch weight in the paper's model, m_o g / v_j (kg/s):
//! a constant flow must exceed it to lift off.
double liftoff_mass_flow(const PaperModel& model);

}  // namespace apogee
