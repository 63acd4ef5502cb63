// One-dimensional searches (scalar_search.hpp): NLopt's bounded maximisation, its result codes
// in words, and the bracketing root finders.

#include "apogee/core/scalar_search.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"

namespace apogee {

std::string nlopt_result_text(int code) {
  switch (code) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stop value reached";
    case NLOPT_FTOL_REACHED:
      return "converged (function tolerance reached)";
    case NLOPT_XTOL_REACHED:
      return "converged (x tolerance reached)";
    case NLOPT_MAXEVAL_REACHED:
      return "stopped: evaluation limit reached";
    case NLOPT_MAXTIME_REACHED:
      return "stopped: time limit reached";
    case NLOPT_FAILURE:
      return "failed (generic NLopt failure)";
    case NLOPT_INVALID_ARGS:
      return "failed: invalid arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "failed: out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "stopped: limited by round-off";
    case NLOPT_FORCED_STOP:
      return "stopped: forced stop";
    default:
      return fmt::format("unknown NLopt result {}", code);
  }
}

namespace {

// NLopt's own failure (not the objective's): the gradient search falls back on it.
class NloptFailure : public PhysicsError {
 public:
  using PhysicsError::PhysicsError;
};

// The seed of NLopt's generator (LD_LBFGS and BOBYQA draw no random numbers; the seed only
// replaces NLopt's seeding from the clock).
constexpr unsigned long kNloptSeed = 1;

// One bounded NLopt search in u = ln x, so that the relative tolerance in x is uniform.
// `objective(u, slope)` returns f(e^u) and, when slope is not null, stores df/du there.
template <class Objective>
ScalarOptimum search_in_log(nlopt::algorithm algorithm, Objective objective, double lo, double hi,
                            double x0, const SearchSettings& settings) {
  ScalarOptimum out;
  // NLopt seeds its random generator from the clock at every optimize() unless the thread has
  // seeded it (2.4 % of a paper case); its generator state is thread-local. Once per thread
  // and instantiation of this template.
  thread_local const bool seeded = (nlopt::srand(kNloptSeed), true);
  (void)seeded;
  const double u_lo = std::log(lo);
  const double u_hi = std::log(hi);
  nlopt::opt opt(algorithm, 1);
  opt.set_lower_bounds(std::vector<double>{u_lo});
  opt.set_upper_bounds(std::vector<double>{u_hi});
  // xtol_rel in x is an absolute tolerance in u = ln x.
  opt.set_xtol_abs(settings.xtol_rel);
  opt.set_maxeval(settings.max_evaluations);
  // One correction pair: in one dimension L-BFGS's inverse Hessian is the latest secant s/y
  // whatever the memory, and NLopt's default memory (max(MEMAVAIL/n, 10) pairs, capped at
  // maxeval) only costs its bookkeeping.
  opt.set_vector_storage(1);
  // NLopt's C++ wrapper turns an exception of the objective into NLOPT_FAILURE ("nlopt
  // failure") and loses it: the objective's own error (e.g. a PhysicsError saying why a flight
  // failed) is kept here, the search stopped, and the error rethrown after it.
  struct Context {
    Objective* objective = nullptr;
    int evaluations = 0;
    std::exception_ptr error;
  } ctx;
  ctx.objective = &objective;
  opt.set_max_objective(
      [](unsigned, const double* u, double* slope, void* data) {
        auto* c = static_cast<Context*>(data);
        ++c->evaluations;
        try {
          return (*c->objective)(u[0], slope);
        } catch (...) {
          c->error = std::current_exception();
          throw nlopt::forced_stop();
        }
      },
      &ctx);
  const double u0 = std::clamp(std::log(x0), u_lo, u_hi);
  opt.set_initial_step(std::vector<double>{std::min(0.25, 0.25 * (u_hi - u_lo))});
  std::vector<double> u{u0};
  double best = 0.0;
  nlopt::result code = nlopt::FAILURE;
  try {
    code = opt.optimize(u, best);
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
    best = objective(u[0], nullptr);
    ++ctx.evaluations;
  } catch (const nlopt::forced_stop&) {
    if (ctx.error)
      std::rethrow_exception(ctx.error);
    throw PhysicsError("the NLopt search was stopped by its objective");
  } catch (const std::runtime_error& e) {
    // nlopt::opt::optimize reports NLOPT_FAILURE as std::runtime_error("nlopt failure").
    throw NloptFailure(fmt::format("the NLopt search failed: {}", e.what()));
  }
  out.x = std::exp(u[0]);
  out.f = best;
  out.evaluations = ctx.evaluations;
  out.nlopt_code = static_cast<int>(code);
  out.status = nlopt_result_text(out.nlopt_code);
  constexpr double kBoundTolerance = 1e-6;
  out.at_lower_bound = u[0] - u_lo < kBoundTolerance;
  out.at_upper_bound = u_hi - u[0] < kBoundTolerance;
  return out;
}

}  // namespace

ScalarOptimum maximize_bounded(const std::function<double(double)>& f, double lo, double hi,
                               double x0, const SearchSettings& settings) {
  return search_in_log(
      nlopt::LN_BOBYQA, [&f](double u, double*) { return f(std::exp(u)); }, lo, hi, x0, settings);
}

ScalarOptimum maximize_bounded_smooth(const std::function<ValueAndSlope(double)>& f, double lo,
                                      double hi, double x0, const SearchSettings& settings) {
  // LD_LBFGS fails (NLOPT_FAILURE) when its line search cannot progress, e.g. on a slope that is
  // not finite (an extreme model) or one that round-off makes inconsistent with a very flat
  // objective. The values alone then decide, from the best point seen.
  double best_x = x0;
  double best_f = -std::numeric_limits<double>::infinity();
  int evaluations = 0;
  try {
    return search_in_log(
        nlopt::LD_LBFGS,
        [&](double u, double* slope) {
          const double x = std::exp(u);
          const ValueAndSlope v = f(x);
          ++evaluations;
          if (v.value > best_f) {
            best_f = v.value;
            best_x = x;
          }
          if (slope != nullptr)
            *slope = x * v.slope;  // df/du = x df/dx
          return v.value;
        },
        lo, hi, x0, settings);
  } catch (const NloptFailure&) {
  }
  ScalarOptimum out =
      maximize_bounded([&f](double x) { return f(x).value; }, lo, hi, best_x, settings);
  out.evaluations += evaluations;
  out.status += " (derivative-free, after LD_LBFGS failed)";
  return out;
}

ScalarOptimum maximize_bounded_smooth_near(const std::function<ValueAndSlope(double)>& f, double lo,
                                           double hi, double x0, double spread,
                                           const SearchSettings& settings) {
  if (!(spread > 1.0))
    throw std::invalid_argument(
        fmt::format("the near search's spread must exceed 1, got {}", spread));
  double start = std::clamp(x0, lo, hi);
  int evaluations = 0;
  for (;;) {
    const double near_lo = std::max(lo, start / spread);
    const double near_hi = std::min(hi, start * spread);
    ScalarOptimum out = maximize_bounded_smooth(f, near_lo, near_hi, start, settings);
    out.evaluations += evaluations;
    const bool on_near_bound =
        (out.at_lower_bound && near_lo > lo) || (out.at_upper_bound && near_hi < hi);
    if (!on_near_bound)
      return out;
    evaluations = out.evaluations;
    start = out.x;
    spread *= spread;
  }
}

namespace {

ScalarRoot solve_in_bracket(const std::function<double(double)>& f, double lo, double hi,
                            double f_lo, double f_hi, int evaluations) {
  ScalarRoot out;
  out.evaluations = evaluations;
  if (const auto problem = bracket_problem(lo, hi, f_lo, f_hi)) {
    out.message = std::isfinite(f_lo) && std::isfinite(f_hi)
                      ? *problem + ": no stationary point inside the bounds"
                      : *problem;
    return out;
  }
  const RootBracket r = solve_bracketed(f, lo, hi, f_lo, f_hi);
  out.evaluations += r.evaluations;
  out.found = true;
  out.x = r.root();
  return out;
}

}  // namespace

ScalarRoot find_root_bracketed(const std::function<double(double)>& f, double lo, double hi) {
  return solve_in_bracket(f, lo, hi, f(lo), f(hi), 2);
}

ScalarRoot find_root_bracketed(const std::function<double(double)>& f, double lo, double hi,
                               double f_lo, double f_hi) {
  return solve_in_bracket(f, lo, hi, f_lo, f_hi, 0);
}

ScalarRoot find_descending_root_near(const std::function<double(double)>& f, double lo, double hi,
                                     double x0, double growth) {
  double factor = growth;
  double a = std::clamp(x0, lo, hi);
  double f_a = f(a);
  int evaluations = 1;
  double b = a;
  double f_b = f_a;
  if (f_a > 0.0) {  // the root lies above: step up
    while (f_b > 0.0 && b < hi) {
      a = b;
      f_a = f_b;
      b = std::min(hi, b * factor);
      factor *= factor;
      f_b = f(b);
      ++evaluations;
    }
  } else {  // the root lies below: step down
    while (f_a <= 0.0 && a > lo) {
      b = a;
      f_b = f_a;
      a = std::max(lo, a / factor);
      factor *= factor;
      f_a = f(a);
      ++evaluations;
    }
  }
  return solve_in_bracket(f, a, b, f_a, f_b, evaluations);
}

}  // namespace apogee
