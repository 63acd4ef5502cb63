// The Boost.Odeint steppers of the equation of motion (ascent_steppers.hpp): dense output and
// controlled Dormand-Prince 5(4) for the ascent and its adjoint.

#include "apogee/models/ascent_steppers.hpp"

namespace apogee {

// odeint copies the stepper, whose Eigen work vectors are default-constructed (uninitialised,
// and always written before they are read); GCC 12 reports those copies as
// -W(maybe-)uninitialized (a pragma does not reach it: the copy is inlined from Eigen's header).
// So the stepper is built here, out of line, in the one file compiled without those warnings
// (CMakeLists.txt).
AscentDenseDopri5 make_ascent_dense_output(double atol, double rtol, double max_dt) {
  return boost::numeric::odeint::make_dense_output(atol, rtol, max_dt, AscentDopri5());
}

AscentControlledDopri5 make_ascent_controlled(double atol, double rtol) {
  return boost::numeric::odeint::make_controlled(atol, rtol, AscentDopri5());
}

AdjointControlledDopri5 make_adjoint_controlled(double atol, double rtol) {
  return boost::numeric::odeint::make_controlled(atol, rtol, AdjointDopri5());
}

PlaneControlledDopri5 make_plane_controlled(double atol, double rtol) {
  return boost::numeric::odeint::make_controlled(atol, rtol, PlaneDopri5());
}

}  // namespace apogee
