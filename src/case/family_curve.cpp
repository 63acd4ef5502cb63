// The apogee curve of a one-parameter family against the offset phi from its optimum (Eqs. 30-31
// on the flights of any flyer): the vertical adaptive flight's and the launch plane's.

#include <algorithm>
#include <optional>

#include "apogee/core/error.hpp"
#include "paper_case.hpp"

namespace apogee {
namespace {

// Eq. 30: q = (1 + phi) q_opt, flown as it is.
Curve constant_q_curve(const GeneralStrategyOptimum& best, const FamilyTrajectory& fly,
                       const AdaptiveSettings& settings, const std::vector<double>& phis) {
  Curve c;
  c.optimum = best.search.x;
  for (double phi : phis) {
    const double q = decision_at_phi(c.optimum, phi);
    CurvePoint p{phi, q, std::nullopt, std::nullopt, std::nullopt};
    try {
      const Trajectory t = fly(q, settings);
      p.burnout_velocity_m_s = t.burnout_velocity_m_s;
      p.apogee_m = t.apogee_m;
    } catch (const PhysicsError&) {
      // no flight at this q: left empty
    }
    c.points.push_back(p);
  }
  return c;
}

// Eq. 31: the flow whose burnout velocity is (1 + phi) v_r,opt. v_r need not be monotonic in
// the flow in variable air: the flow is taken on the branch through the optimum, by stepping
// from the optimum's flow (factor 1.05) towards the bound until v_r crosses the target, then
// the root in that step.
Curve constant_flow_curve(const GeneralStrategyOptimum& best, const FamilyTrajectory& fly,
                          const AdaptiveSettings& settings, const std::vector<double>& phis) {
  Curve c;
  c.optimum = best.trajectory.burnout_velocity_m_s;
  auto v_r = [&](double mdot) { return fly(mdot, settings).burnout_velocity_m_s; };
  const double x_opt = best.search.x;
  for (double phi : phis) {
    const double v = c.optimum * (1.0 + phi / 100.0);
    std::optional<double> mdot;
    if (phi == 0.0) {
      mdot = x_opt;
    }
    const bool up = phi > 0.0;
    for (double x = x_opt; !mdot && (up ? x < best.hi : x > best.lo);) {
      const double x_next = up ? std::min(x * 1.05, best.hi) : std::max(x / 1.05, best.lo);
      try {
        mdot = bracketed_root([&](double m) { return v_r(m) - v; }, std::min(x, x_next),
                              std::max(x, x_next));
      } catch (const PhysicsError&) {
        break;  // below the lift-off flow
      }
      x = x_next;
    }
    CurvePoint p{phi, std::nullopt, std::nullopt, std::nullopt, std::nullopt};
    if (mdot) {
      const Trajectory t = fly(*mdot, settings);
      p.decision = *mdot;
      p.burnout_velocity_m_s = t.burnout_velocity_m_s;
      p.apogee_m = t.apogee_m;
    }
    c.points.push_back(p);
  }
  return c;
}

}  // namespace

Curve family_curve(BurnProgram program, const GeneralStrategyOptimum& best,
                   const FamilyTrajectory& fly, const AdaptiveSettings& settings,
                   const std::vector<double>& phis) {
  return program == BurnProgram::kConstantQ ? constant_q_curve(best, fly, settings, phis)
                                            : constant_flow_curve(best, fly, settings, phis);
}

}  // namespace apogee
