#pragma once
// Boost.Odeint steppers for the one equation of motion (equation_of_motion.hpp): the state is an
// Eigen::Vector3d, added and scaled as a whole by odeint's vector_space_algebra.

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "apogee/models/equation_of_motion.hpp"
#include "apogee/models/plane_model.hpp"

namespace apogee {

//! Classical fourth-order Runge-Kutta on the state (fixed steps).
using AscentRk4 =
    boost::numeric::odeint::runge_kutta4<AscentState, double, AscentState, double,
                                         boost::numeric::odeint::vector_space_algebra>;
//! Dormand-Prince 5(4), for the controlled stepper with dense output.
using AscentDopri5 =
    boost::numeric::odeint::runge_kutta_dopri5<AscentState, double, AscentState, double,
                                               boost::numeric::odeint::vector_space_algebra>;

//! The controlled, dense-output Dormand-Prince stepper at the tolerances atol and rtol, its steps
//! at most max_dt long (0: unlimited). A coast needs the limit: far past the apogee a trial step
//! can reach altitudes where exp(-h / H) overflows, and a non-finite error estimate does not
//! reject the step.
using AscentDenseDopri5 = boost::numeric::odeint::result_of::make_dense_output<AscentDopri5>::type;
AscentDenseDopri5 make_ascent_dense_output(double atol, double rtol, double max_dt = 0.0);

//! The longest coast step: a tenth of the time to the apogee in vacuum, v / g (s).
inline double coast_max_step(double v_m_s, double g_m_s2) {
  return 0.1 * v_m_s / g_m_s2;
}
//! The controlled Dormand-Prince stepper (no dense output) at the tolerances atol and rtol.
using AscentControlledDopri5 =
    boost::numeric::odeint::result_of::make_controlled<AscentDopri5>::type;
AscentControlledDopri5 make_ascent_controlled(double atol, double rtol);

//! The state with its costates (h, v, m, lambda_h, lambda_v, lambda_m), for the necessary
//! conditions of the optimal program (indirect_optimal.hpp).
using AdjointState = Eigen::Matrix<double, 6, 1>;
using AdjointDopri5 =
    boost::numeric::odeint::runge_kutta_dopri5<AdjointState, double, AdjointState, double,
                                               boost::numeric::odeint::vector_space_algebra>;
//! The controlled Dormand-Prince stepper on the state with its costates.
using AdjointControlledDopri5 =
    boost::numeric::odeint::result_of::make_controlled<AdjointDopri5>::type;
AdjointControlledDopri5 make_adjoint_controlled(double atol, double rtol);

//! Dormand-Prince 5(4) on the state of a flight in the launch plane (plane_model.hpp), and its
//! controlled stepper at the tolerances atol and rtol.
using PlaneDopri5 =
    boost::numeric::odeint::runge_kutta_dopri5<PlaneState, double, PlaneState, double,
                                               boost::numeric::odeint::vector_space_algebra>;
using PlaneControlledDopri5 = boost::numeric::odeint::result_of::make_controlled<PlaneDopri5>::type;
PlaneControlledDopri5 make_plane_controlled(double atol, double rtol);

}  // namespace apogee
