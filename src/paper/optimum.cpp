// The optimum of each strategy for the paper's model (optimum.hpp, section 3): trajectories,
// the bounded searches, the Eq. 19 roots and the error estimates of the implicit scheme.

#include "apogee/paper/optimum.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/models/liftoff.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/constant_q.hpp"
#include "apogee/paper/implicit_scheme.hpp"
#include "apogee/paper/stationarity.hpp"

namespace apogee {

Trajectory with_coast(const PaperModel& model, const BurnoutState& b) {
  // A rocket that lifts off never sinks below its pad nor falls during the burn; for a mass
  // ratio within ~1e-7 of 1 the closed form's cancelling terms leave h_r and v_r at -1e-17 m and
  // -1e-13 m/s, which is round-off, not a state.
  const double v_r = std::max(0.0, b.v_r);
  const Coast coast(model.k_r(), model.g, v_r);
  Trajectory t;
  t.burn_time_s = b.t_r;
  t.burnout_velocity_m_s = v_r;
  t.burnout_altitude_m = std::max(0.0, b.h_r);
  t.coast_altitude_m = coast.height();
  t.coast_time_s = coast.time_to_apogee();
  t.apogee_m = t.burnout_altitude_m + t.coast_altitude_m;  // Eq. 18
  return t;
}

Trajectory constant_q_trajectory(const PaperModel& model, double q, Quadrature rule) {
  return with_coast(model, ConstantQBurn(model, q).burnout(rule));
}

Trajectory constant_flow_implicit_trajectory(const PaperModel& model, double mass_flow,
                                             int intervals, ImplicitSeries* nodes) {
  check_flow_liftoff(model, mass_flow);
  return with_coast(
      model, integrate_implicit(model, ConstantFlowProgram(model, mass_flow), intervals, nodes));
}

FlowApogeeSlope constant_flow_apogee_and_slope(const PaperModel& model, double mass_flow,
                                               int intervals, ImplicitSeries* nodes) {
  check_flow_liftoff(model, mass_flow);
  const ImplicitFlowSlope b = constant_flow_implicit_slope(model, mass_flow, intervals, nodes);
  FlowApogeeSlope out;
  out.trajectory = with_coast(model, b.burnout);
  out.slope = b.dh_r_dmdot +
              coast_height_derivative(model, out.trajectory.burnout_velocity_m_s) * b.dv_r_dmdot;
  return out;
}

Trajectory approximate_flow_trajectory(const PaperModel& model, double mass_flow,
                                       const SolverSettings& s) {
  return with_coast(model, ApproximateConstantFlowBurn(model, mass_flow, s.correction).burnout());
}

namespace {

// The first bracket of an Eq. 19 root about the search's optimum, x (1 +- 1e-6): the gradient
// search lands within ~1e-12 of it, and the bracket grows (squaring the factor) if not.
constexpr double kRootBracketGrowth = 1.0 + 1e-6;

// The near bracket of both searches about their starts (maximize_bounded_smooth_near): a few
// times the starts' error on the paper's cases (1 % for q, a few % for the mass flow), so that
// LD_LBFGS's first step, which runs to a bound, lands near the optimum; a bracket that holds no
// optimum grows. Measured (wide search -> near bracket), evaluations summed over the paper's
// vehicle at r = 1.5 ... 12 and over the 90 specs of tests/paper/test_optimum.cpp's spread:
// constant q, search and Eq. 19 root, 200 -> 187 and 935 -> 870; constant flow, 180 -> 157 and
// 779 -> 724, and 140 and 688 from constant_flow_search_start's quadratic fit in ln r (the
// linear fit before it was 17 % off at r = 2 and 7 % at r = 8). The optima agree to 3e-12.
constexpr double kSearchStartSpread = 1.2;

// What a search computed at its last two evaluations, so that its optimum is not flown again:
// NLopt returns its final iterate, the last point evaluated or, when the line search's last
// trial was rejected, the one before (on a flat maximum round-off decides which holds the
// largest value). Two slots, filled in turn: their storage is reused.
template <class T>
class RecentEvaluations {
 public:
  //! The slot the next evaluation fills (an older one's contents, to be overwritten); it counts
  //! as evaluated at x only after keep(x), so a computation that throws leaves nothing behind.
  T& next() {
    Slot& s = slots_[1 - last_];
    s.used = false;
    return s.value;
  }
  void keep(double x) {
    last_ = 1 - last_;
    slots_[last_].x = x;
    slots_[last_].used = true;
  }
  //! What was computed at x, or nullptr if x is not one of the last two points kept.
  T* at(double x) {
    for (Slot& s : slots_) {
      if (s.used && s.x == x)
        return &s.value;
    }
    return nullptr;
  }

 private:
  struct Slot {
    double x = 0.0;
    bool used = false;
    T value{};
  };
  std::array<Slot, 2> slots_;
  int last_ = 1;
};

// The tightest bracket of a descending root among the points a search evaluated: the largest x
// with f > 0, if it lies below the smallest x with f <= 0. None when a sign is missing or the
// signs interleave (- + -); the caller then grows a bracket itself. Slopes that are not finite
// are no ends.
class DescendingBracket {
 public:
  void offer(double x, double f) {
    if (!std::isfinite(f))
      return;
    if (f > 0.0 && (!lo_ || x > lo_->first))
      lo_ = {x, f};
    if (f <= 0.0 && (!hi_ || x < hi_->first))
      hi_ = {x, f};
  }
  bool found() const { return lo_ && hi_ && lo_->first < hi_->first; }
  double lo() const { return lo_->first; }
  double hi() const { return hi_->first; }
  double f_lo() const { return lo_->second; }
  double f_hi() const { return hi_->second; }

 private:
  std::optional<std::pair<double, double>> lo_, hi_;
};

// Richardson extrapolation of a result of order p computed at resolution n and n/2.
ErrorEstimate richardson(double fine, double coarse, int order) {
  const double factor = std::pow(2.0, order);
  const double extrapolated = (factor * fine - coarse) / (factor - 1.0);
  return {extrapolated, fine - extrapolated};
}

// The other resolution of an error estimate at resolution n: n/2 when that is a valid
// resolution, otherwise 2n (the estimate is then made the other way round).
int estimate_intervals(int n) {
  return n >= 4 && n % 2 == 0 ? n / 2 : 2 * n;
}

// The error estimate of `fine`, the apogee at resolution n, from `other`, the apogee at
// estimate_intervals(n).
ErrorEstimate implicit_estimate(int n, double fine, double other) {
  if (estimate_intervals(n) < n) {
    return richardson(fine, other, 2);
  }
  const ErrorEstimate e = richardson(other, fine, 2);
  return {e.extrapolated, fine - e.extrapolated};
}

// Bounds the user gave (--q-bounds, --mass-flow-bounds) that are no interval are a usage
// error; default bounds that are none come from an extreme model (a dry mass of 5e-324 kg
// makes the lift-off flow 0, a Cd of 1e308 the fast flow infinite): the case fails, saying so.
void check_bounds(double lo, double hi, const char* what, bool given) {
  if (lo > 0.0 && hi > lo && std::isfinite(hi))
    return;
  if (given) {
    throw UsageError(fmt::format("{} bounds must satisfy 0 < low < high, got [{}, {}]", what,
                                 value_text(lo), value_text(hi)));
  }
  throw PhysicsError(fmt::format(
      "the default {} bounds [{}, {}] {} of this case are no interval (0 < low < high, "
      "finite): the model is too extreme for a search; give the bounds on the command line",
      what, value_text(lo), value_text(hi), std::string_view(what) == "q" ? "m/s" : "kg/s"));
}

}  // namespace

std::pair<double, double> default_q_bounds(const PaperModel& model) {
  const double dv = model.ideal_delta_v();
  return {kQLowerBound * dv, kQUpperBound * dv};
}

std::pair<double, double> default_mass_flow_bounds(const PaperModel& model,
                                                   const SolverSettings& s) {
  const double liftoff = liftoff_mass_flow(model);
  const double fast = ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(
      model, 2.0 * model.ideal_delta_v(), s.correction.phi_r);
  return {liftoff * (1.0 + kMassFlowLowerMargin), std::max(kMassFlowUpperFactor * liftoff, fast)};
}

double constant_flow_search_start(const PaperModel& model, const SolverSettings& s) {
  const double ln_r = std::log(model.mass_ratio());
  return ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(
      model, std::sqrt(model.g / model.k_r()) * (1.47 + 0.37 * ln_r * ln_r), s.correction.phi_r);
}

double constant_q_search_start(const PaperModel& model) {
  return std::sqrt(model.g / model.k_r()) * (1.0 + 0.44 * std::log(model.mass_ratio()));
}

ConstantQOptimum optimize_constant_q(const PaperModel& model, const SolverSettings& s,
                                     const SearchBounds& bounds) {
  if (!(model.K > 0.0)) {
    throw PhysicsError(
        "constant q is undefined without drag (K = 0: q = sqrt((mdot v_j - m g)/K)); give "
        "drag_coefficient > 0 (without drag the best burn is an impulse)");
  }
  ConstantQOptimum out;
  const auto [lo, hi] = default_q_bounds(model);
  out.q_lo = bounds.q_lo.value_or(lo);
  out.q_hi = bounds.q_hi.value_or(hi);
  check_bounds(out.q_lo, out.q_hi, "q", bounds.q_lo || bounds.q_hi);
  const double x0 = model.K > 0.0 ? constant_q_search_start(model) : out.q_hi;
  // The search uses the slope dh/dq of Eq. 19 (§9.6, corrected); the trajectory of its last
  // points is kept, so that its optimum is not flown again, and the slopes it saw bracket the
  // Eq. 19 root.
  RecentEvaluations<Trajectory> evaluated;
  DescendingBracket seen;
  out.search = maximize_bounded_smooth_near(
      [&](double q) {
        const ConstantQApogeeSlope a = constant_q_apogee_and_slope(model, q);
        evaluated.next() = a.trajectory;
        evaluated.keep(q);
        seen.offer(q, a.slope.total());
        return ValueAndSlope{a.trajectory.apogee_m, a.slope.total()};
      },
      out.q_lo, out.q_hi, x0, kSearchStartSpread, s.search);
  const double q = out.search.x;
  const Trajectory* at_optimum = evaluated.at(q);
  out.trajectory = at_optimum ? *at_optimum : constant_q_trajectory(model, q);
  const double check = constant_q_trajectory(model, q, Quadrature::kCheck).apogee_m;
  out.quadrature_error = {check, out.trajectory.apogee_m - check};
  // The Eq. 19 root by dh/dq alone, in the tightest sign change of the slopes the search saw
  // (the same function, so no end is evaluated again), else in a bracket grown from the
  // search's optimum (kRootBracketGrowth first). The search only says where to look: a wrong
  // guess costs evaluations, not correctness.
  const auto slope = [&](double x) { return constant_q_altitude_derivative(model, x).total(); };
  out.root = seen.found()
                 ? find_root_bracketed(slope, seen.lo(), seen.hi(), seen.f_lo(), seen.f_hi())
                 : find_descending_root_near(slope, out.q_lo, out.q_hi, q, kRootBracketGrowth);
  if (out.root.found) {
    out.root_trajectory = constant_q_trajectory(model, out.root.x);
  }
  const int N = s.intervals;
  const ConstantQBurn burn(model, q);
  ImplicitFlight at_N(model, burn, N, &out.implicit_nodes);
  ImplicitFlight other(model, burn, estimate_intervals(N), nullptr);
  if (other.intervals() < N) {
    fly_halved(at_N, other);
  } else {
    fly_halved(other, at_N);
  }
  out.implicit = with_coast(model, at_N.burnout());
  out.implicit_error =
      implicit_estimate(N, out.implicit.apogee_m, with_coast(model, other.burnout()).apogee_m);
  return out;
}

namespace {

// The approximate model (Eqs. 10-13) beside the numerical optimum in `out`: the root of its
// corrected dh/dv_r (Eq. 19) over the burnout velocity v_r of Eq. 13 and the model's
// trajectory at its flow; or why it is unavailable.
void attach_approximate(const PaperModel& model, const SolverSettings& s,
                        ConstantFlowOptimum& out) {
  if (!(model.K > 0.0)) {
    out.approximate_unavailable = "the approximate model (Eqs. 10-13) needs drag (K > 0)";
    return;
  }
  const double phi_r = s.correction.phi_r;
  const double v_of_mdot_lo = std::sqrt(std::max(
      0.0,
      (phi_r * ApproximateConstantFlowBurn::minimum_mass_flow(model, s.correction) * model.v_j -
       model.m_r * model.g) /
          model.K));
  const double v_lo =
      std::max(v_of_mdot_lo * (1.0 + 1e-9),
               std::sqrt(std::max(
                   0.0, (phi_r * out.mass_flow_lo * model.v_j - model.m_r * model.g) / model.K)));
  // Eq. 13 lets v_r grow without limit with the flow, past what any burn reaches: the upper
  // end is the impulsive limit v_j ln r (beyond it the approximate h(v_r) rises again, an
  // artefact of the approximation).
  const double v_hi =
      std::min(model.ideal_delta_v(),
               std::sqrt((phi_r * out.mass_flow_hi * model.v_j - model.m_r * model.g) / model.K));
  // Bracket grown from the numerical optimum's burnout velocity (the two models' optima lie within
  // a few per cent of each other for the paper's cases).
  const double v_guess = out.trajectory.burnout_velocity_m_s;
  if (!(v_hi > v_lo)) {
    out.approximate_unavailable =
        "the approximate model is not defined inside the mass-flow bounds";
    return;
  }
  out.approximate_root = find_descending_root_near(
      [&](double v_r) {
        return approximate_flow_altitude_derivative(model, v_r, s.correction).total();
      },
      v_lo, v_hi, v_guess, 1.02);
  if (!out.approximate_root.found) {
    out.approximate_unavailable = out.approximate_root.message;
    return;
  }
  out.approximate_mass_flow = ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(
      model, out.approximate_root.x, phi_r);
  out.approximate = approximate_flow_trajectory(model, out.approximate_mass_flow, s);
}

}  // namespace

ConstantFlowOptimum optimize_constant_flow(const PaperModel& model, const SolverSettings& s,
                                           const SearchBounds& bounds) {
  ConstantFlowOptimum out;
  const auto [lo, hi] = default_mass_flow_bounds(model, s);
  out.mass_flow_lo = bounds.mass_flow_lo.value_or(lo);
  out.mass_flow_hi = bounds.mass_flow_hi.value_or(hi);
  check_bounds(out.mass_flow_lo, out.mass_flow_hi, "mass flow",
               bounds.mass_flow_lo || bounds.mass_flow_hi);
  const double liftoff = liftoff_mass_flow(model);
  if (!(out.mass_flow_lo > liftoff)) {
    throw UsageError(fmt::format(
        "the lower mass-flow bound {} kg/s must exceed the lift-off flow m_o g / v_j = {}",
        out.mass_flow_lo, quantity_text(liftoff, "kg/s")));
  }
  const int N = s.intervals;
  const double x0 = model.K > 0.0 ? constant_flow_search_start(model, s) : out.mass_flow_hi;
  // The search uses the scheme's exact slope dh/dmdot (§5.1); the trajectory and the nodes of
  // its last points are kept, so that its optimum is not flown again.
  struct FlownFlow {
    Trajectory trajectory;
    ImplicitSeries nodes;
  };
  RecentEvaluations<FlownFlow> evaluated;
  out.search = maximize_bounded_smooth_near(
      [&](double mdot) {
        FlownFlow& flown = evaluated.next();
        const FlowApogeeSlope a = constant_flow_apogee_and_slope(model, mdot, N, &flown.nodes);
        flown.trajectory = a.trajectory;
        evaluated.keep(mdot);
        return ValueAndSlope{a.trajectory.apogee_m, a.slope};
      },
      out.mass_flow_lo, out.mass_flow_hi, x0, kSearchStartSpread, s.search);
  if (FlownFlow* at_optimum = evaluated.at(out.search.x)) {
    out.trajectory = at_optimum->trajectory;
    out.implicit_nodes = std::move(at_optimum->nodes);
  } else {
    out.trajectory = constant_flow_implicit_trajectory(model, out.search.x, N, &out.implicit_nodes);
  }
  attach_approximate(model, s, out);
  // The optimum's flight at the estimate's resolution and the approximate flow's flight at N,
  // side by side.
  const ConstantFlowProgram optimum(model, out.search.x);
  ImplicitFlight other(model, optimum, estimate_intervals(N), nullptr);
  if (!out.approximate_unavailable) {
    check_flow_liftoff(model, out.approximate_mass_flow);
    const ConstantFlowProgram approximate(model, out.approximate_mass_flow);
    ImplicitFlight at_approximate(model, approximate, N, nullptr);
    fly_together(other, at_approximate);
    out.flown_at_approximate = with_coast(model, at_approximate.burnout());
  }
  other.finish();
  out.implicit_error =
      implicit_estimate(N, out.trajectory.apogee_m, with_coast(model, other.burnout()).apogee_m);
  return out;
}

}  // namespace apogee
