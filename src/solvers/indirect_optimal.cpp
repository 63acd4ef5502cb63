// The indirect method's solve (indirect_optimal.hpp): each extremal from the impulse's ends or
// full flow at launch flown (boost, singular arc, coast), the highest apogee kept and checked, and
// its program as the direct method's warm start. The phases: phase_integrator.hpp and the files
// it names; the checks: optimality_checks.cpp.
#include "apogee/solvers/indirect_optimal.hpp"

#include <algorithm>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "apogee/core/error.hpp"
#include "indirect_boost.hpp"
#include "indirect_context.hpp"
#include "phase_integrator.hpp"
#include "singular_arc.hpp"

namespace apogee {
namespace {

using indirect::Context;
using indirect::ImpulseEnd;

// The program from one end of the impulse (unbounded) or from full flow at launch (bounded),
// without the checks.
IndirectResult fly_from(const Context& ctx, const ImpulseEnd& start,
                        std::vector<IndirectSample>* samples) {
  const DirectProblem& problem = ctx.problem;
  indirect::PhaseIntegrator f(ctx, AscentState(problem.h_o, 0.0, problem.m_o), 0.0, samples);
  if (indirect::fly_boost(f, start)) {
    indirect::burn_along_surface(f, start.kink);
    f.merge_phases();
  }
  f.finish();
  return std::move(f.result);
}

}  // namespace

IndirectResult solve_indirect(const DirectProblem& problem, const IndirectSettings& settings,
                              std::vector<IndirectSample>* samples) {
  check_problem(problem);
  if (problem.max_dynamic_pressure_Pa && !problem.dynamics.density) {
    throw std::invalid_argument("solve_indirect: a max-q limit needs dynamics.density");
  }
  if (!problem.dynamics.kink_mach.empty() && !problem.dynamics.speed_of_sound) {
    throw std::invalid_argument("solve_indirect: kinks of Cd(Mach) need dynamics.speed_of_sound");
  }
  const Context ctx(problem, settings);
  // Each end of the impulse starts an extremal (several only across Cd(Mach) kinks): the
  // highest apogee is the optimum; a start whose flight fails is passed over while another
  // flies.
  const std::vector<ImpulseEnd> starts =
      ctx.bounded() ? std::vector<ImpulseEnd>{ImpulseEnd{}} : indirect::impulse_ends(ctx);
  std::optional<IndirectResult> best;
  std::vector<IndirectSample> best_samples, trial_samples;
  for (const ImpulseEnd& start : starts) {
    trial_samples.clear();
    IndirectResult r;
    try {
      r = fly_from(ctx, start, samples != nullptr ? &trial_samples : nullptr);
    } catch (const PhysicsError&) {
      if (starts.size() == 1 || (&start == &starts.back() && !best))
        throw;
      continue;
    }
    if (!best || r.flight.apogee_m > best->flight.apogee_m) {
      best = std::move(r);
      best_samples.swap(trial_samples);
    }
  }
  IndirectResult r = std::move(*best);
  if (samples != nullptr)
    samples->insert(samples->end(), best_samples.begin(), best_samples.end());
  r.rhs_evaluations = ctx.evaluations;
  if (settings.check)
    r.checks = check_optimality(problem, r, settings);
  return r;
}

std::vector<DirectSegment> indirect_warm_start(const DirectProblem& problem,
                                               const IndirectSettings& settings,
                                               const IndirectResult& result, int segments) {
  if (segments < 2)
    throw std::invalid_argument("indirect_warm_start: segments must be >= 2");
  IndirectSettings again = settings;
  again.arc_exit_time = result.arc_exit_time;
  again.check = false;
  std::vector<IndirectSample> samples;
  solve_indirect(problem, again, &samples);
  auto mass_at = [&](double t) {
    const auto after = std::find_if(samples.begin(), samples.end(),
                                    [t](const IndirectSample& s) { return s.t >= t; });
    if (after == samples.end())
      return problem.m_r;
    if (after == samples.begin() || after->t <= std::prev(after)->t)
      return after->m;
    const IndirectSample &a = *std::prev(after), &b = *after;
    return a.m + (b.m - a.m) * (t - a.t) / (b.t - a.t);
  };
  const double t_r = result.flight.burn_time_s, t_tiny = 1e-4 * t_r;
  std::vector<DirectSegment> out;
  if (result.impulse_mass > 0.0)
    out.push_back({t_tiny, result.impulse_mass / t_tiny});
  const int rest = segments - static_cast<int>(out.size());
  double m_prev = problem.m_o - result.impulse_mass;
  for (int i = 1; i <= rest; ++i) {
    const double m_i = i == rest ? problem.m_r : mass_at(t_r * i / rest);
    out.push_back({t_r / rest, (m_prev - m_i) / (t_r / rest)});
    m_prev = m_i;
  }
  return out;
}

}  // namespace apogee
