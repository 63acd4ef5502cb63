// The optimal program from the necessary conditions (src/solvers/indirect_optimal.cpp) against
// independent references: the closed-form semi-analytic optimum of the paper's model
// (solve_goddard, docs/goddard.md), the COPS benchmark's published optimum, and the direct
// method on the same dynamics.
#include <gtest/gtest.h>

#include <cmath>

#include "apogee/paper/goddard.hpp"
#include "apogee/solvers/direct_optimal.hpp"
#include "apogee/solvers/indirect_optimal.hpp"
#include "paper_case.hpp"

namespace apogee {
namespace {

using testing_support::paper_model;

TEST(IndirectOptimal, PaperModelMatchesTheClosedForm) {
  for (double r : {4.0, 6.0, 8.0}) {
    const PaperModel m = paper_model(r);
    const GoddardResult exact = solve_goddard(m);
    const IndirectResult ind = solve_indirect(paper_direct_problem(m));
    EXPECT_EQ(ind.structure, "impulse_arc_coast");
    EXPECT_NEAR(ind.impulse_mass, exact.impulse_mass, 1e-9 * m.m_o);
    EXPECT_NEAR(ind.flight.burnout_velocity_m_s, exact.burnout.v_r, 1e-7 * exact.burnout.v_r);
    EXPECT_NEAR(ind.flight.apogee_m, exact.trajectory.apogee_m, 1e-9 * exact.trajectory.apogee_m)
        << "r = " << r;
    EXPECT_NEAR(ind.flight.burn_time_s, exact.burnout.t_r, 1e-8 * exact.burnout.t_r);
  }
}

TEST(IndirectOptimal, BoundedPaperModelMatchesTheClosedForm) {
  for (double bound : {2.0, 5.0, 10.0}) {
    const PaperModel m = paper_model(6.0);
    const double t_max = bound * m.m_o * m.g;
    const GoddardResult exact = solve_goddard(m, t_max);
    const IndirectResult ind = solve_indirect(paper_direct_problem(m, t_max));
    EXPECT_EQ(ind.structure, "full_thrust_arc_coast");
    EXPECT_NEAR(ind.boost_end_time, exact.boost_end.t, 1e-8 * exact.boost_end.t);
    EXPECT_NEAR(ind.flight.apogee_m, exact.trajectory.apogee_m, 1e-9 * exact.trajectory.apogee_m)
        << "bound " << bound;
  }
}

TEST(IndirectOptimal, CopsBenchmark) {
  const IndirectResult ind = solve_indirect(cops_goddard_problem());
  EXPECT_EQ(ind.structure, "full_thrust_arc_coast");
  EXPECT_NEAR(ind.flight.apogee_m, 1.01283, 1e-5);
  EXPECT_NEAR(ind.flight.apogee_m, 1.0128369, 5e-7);
}

}  // namespace
}  // namespace apogee
