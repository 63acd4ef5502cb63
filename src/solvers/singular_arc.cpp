// The singular arc of the indirect solver's burn (singular_arc.hpp): to burnout, across Cd(Mach)
// kinks, or under a bound to its exit, found where the switching function returns to 0 at
// burnout after full flow from there.
#include "singular_arc.hpp"

#include <algorithm>
#include <iterator>
#include <vector>

#include "apogee/core/roots.hpp"
#include "costates.hpp"
#include "kink_arcs.hpp"

namespace apogee::indirect {
namespace {

// The arc from (t_1, x_1) under a bound: where it is left (t_e) for full flow to burnout.
class ArcExit {
 public:
  ArcExit(const Context& ctx, const AscentState& x_1, double t_1)
      : ctx_(ctx), x_1_(x_1), t_1_(t_1) {}

  //! Flies the arc until burnout or the bound (keeping its steps): event 0 burnout, 1 bound.
  PhaseEnd fly_to_bound() {
    const Context& ctx = ctx_;
    const Event below_bound = [&ctx](const AscentState& y, double) {
      const DynamicsPartials p = ctx.partials(y);
      const SurfacePoint s = singular_surface(p, y[kVelocity], y[kMass]);
      return ctx.full_flow(p.D, p.c, y[kMass]) -
             singular_mass_flow(p, s, y[kVelocity], y[kMass], ctx.tau);
    };
    PhaseIntegrator arc(ctx_, x_1_, t_1_, &steps_);
    return arc.fly(GoddardPhase::kArc, {burnt_out(), below_bound});
  }
  //! The exit: the root in [t_1, t_hit] of the switching function at burnout, or an end of
  //! the interval where it keeps one sign (at once: full flow throughout; at t_hit).
  double search(double t_hit) const {
    auto f = [this](double te) { return switching_at_burnout(te); };
    const double f_lo = f(t_1_), f_hi = f(t_hit);
    if (bracket_problem(t_1_, t_hit, f_lo, f_hi))
      return f_hi < 0.0 ? t_1_ : t_hit;
    return solve_bracketed(f, t_1_, t_hit, f_lo, f_hi).root();
  }
  //! Arc until t_e, then full flow to burnout, onto `f` (at (t_1, x_1)).
  void burn(double t_e, PhaseIntegrator& f) const {
    if (t_e > t_1_) {
      const PhaseEnd e = f.fly(GoddardPhase::kArc, {burnt_out(), until(t_e)});
      if (e.event == 0)
        return;
    }
    f.full_flow({burnt_out()});
  }

 private:
  Event burnt_out() const {
    return [m_r = ctx_.problem.m_r](const AscentState& y, double) { return y[kMass] - m_r; };
  }
  static Event until(double te) {
    return [te](const AscentState&, double tt) { return te - tt; };
  }
  // The state where the arc is left at te (te <= t_1: at once), integrated from the last kept
  // step of fly_to_bound before te.
  PhaseEnd exit_state(double te) const {
    if (te <= t_1_)
      return {x_1_, t_1_, 0};
    const auto at = std::lower_bound(steps_.begin(), steps_.end(), te,
                                     [](const IndirectSample& s, double tt) { return s.t < tt; });
    if (at != steps_.end() && at->t == te)
      return {AscentState(at->h, at->v, at->m), te, 1};
    const IndirectSample& from = *std::prev(at);
    PhaseIntegrator arc(ctx_, AscentState(from.h, from.v, from.m), from.t, nullptr);
    return arc.fly(GoddardPhase::kArc, {burnt_out(), until(te)});
  }
  // The switching function at burnout after an arc exit at te (0 at the junction).
  double switching_at_burnout(double te) const {
    const PhaseEnd exit = exit_state(te);
    PhaseIntegrator full(ctx_, exit.x, exit.t, nullptr);
    full.full_flow({burnt_out()});
    const std::vector<IndirectPhase>& to_burnout = full.result.phases;
    const Augmented y0 = with_arc_costates(ctx_, exit.x);
    Augmented y = y0;
    for (const IndirectPhase& ph : to_burnout) {
      y.head<3>() = ph.x_start;
      y = integrate_costates(ctx_, ph.kind, y, ph.t_start, ph.t_end, [](const Augmented&) {});
    }
    return conditions_at(ctx_, to_burnout.back().kind, y, scales_at(ctx_, y0)).switching;
  }

  const Context& ctx_;
  AscentState x_1_;
  double t_1_;
  std::vector<IndirectSample> steps_;
};

}  // namespace

// The arc runs to burnout unless its flow would exceed the bound first; then the arc ends
// earlier, at the exit where the switching function returns to 0 at burnout
// (docs/theory/goddard.md, "General models", bounded arcs), and full flow follows to burnout.
void burn_along_surface(PhaseIntegrator& f, int kink) {
  const Context& ctx = f.ctx;
  const double m_r = ctx.problem.m_r;
  if (ctx.holds_kinks()) {
    burn_across_kinks(f, kink);
    return;
  }
  if (!ctx.bounded()) {  // unbounded: the arc runs to burnout
    const Event burnt_out = [m_r](const AscentState& y, double) { return y[kMass] - m_r; };
    f.fly(GoddardPhase::kArc, {burnt_out});
    return;
  }
  ArcExit exit(ctx, f.x, f.t);
  const PhaseEnd arc = exit.fly_to_bound();
  double t_e = 2.0 * arc.t + 1.0;  // no exit: the arc reaches burnout
  if (ctx.settings.arc_exit_time) {
    t_e = *ctx.settings.arc_exit_time;
    f.result.arc_exit_time = t_e;
  } else if (arc.event == 1) {
    t_e = exit.search(arc.t);
    f.result.arc_exit_time = t_e;
  }
  exit.burn(t_e, f);
}

}  // namespace apogee::indirect
