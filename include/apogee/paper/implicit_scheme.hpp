#pragma once
// The paper's implicit, Crank-Nicolson-like scheme for Eq. 1a (section 2.4, Eq. 17).

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

//! Nodes of an implicit-scheme trajectory, for printing and for the loads. Index n = 0..N.
struct ImplicitSeries {
  std::vector<double> t, m, mass_flow, v, h;
  //! The node (t, m, mdot, v, h) appended.
  void push(double t_s, double m_kg, double mdot_kg_s, double v_m_s, double h_m) {
    t.push_back(t_s);
    m.push_back(m_kg);
    mass_flow.push_back(mdot_kg_s);
    v.push_back(v_m_s);
    h.push_back(h_m);
  }
  //! Emptied (the storage kept) for `intervals` steps, then the launch node: at rest, mass m
  //! and mass flow mdot.
  void start(int intervals, double m_kg, double mdot_kg_s) {
    for (std::vector<double>* column : {&t, &m, &mass_flow, &v, &h}) {
      column->clear();
      column->reserve(static_cast<std::size_t>(intervals) + 1);
    }
    push(0.0, m_kg, mdot_kg_s, 0.0, 0.0);
  }
};

//! True when a program gives its mass flow from its mass (ConstantQBurn::mass_flow_at_mass).
template <class Program, class = void>
struct HasMassFlowAtMass : std::false_type {};
template <class Program>
struct HasMassFlowAtMass<
    Program, std::void_t<decltype(std::declval<const Program&>().mass_flow_at_mass(0.0))>>
    : std::true_type {};

//! The program's mass flow at t, where its mass is m: from the mass when the program can (Eq. 5
//! for constant q: the same value without a second exp), else mass_flow(t).
template <class Program>
double mass_flow_of(const Program& program, double t, double m) {
  if constexpr (HasMassFlowAtMass<Program>::value) {
    return program.mass_flow_at_mass(m);
  } else {
    return program.mass_flow(t);
  }
}

//! The checks of one step of the scheme (C of Eq. 17d, v^{n+1} of Eq. 17b at t^{n+1}).
//! @throw PhysicsError if C overflowed or the velocity would become negative.
inline void check_implicit_step(double C, double v_next, double t_next, double m_next,
                                double mdot_next, double thrust_N) {
  if (!std::isfinite(C)) {
    throw PhysicsError(fmt::format(
        "the implicit scheme overflows at t = {} s (mass {}, mass flow {}, thrust {}): the burn "
        "is beyond the range of doubles",
        t_next, quantity_text(m_next, "kg"), quantity_text(mdot_next, "kg/s"),
        quantity_text(thrust_N, "N")));
  }
  if (!(v_next >= 0.0)) {
    throw PhysicsError(fmt::format(
        "thrust below weight at t = {} s (mass {} kg, mass flow {} kg/s): the rocket cannot rise",
        t_next, m_next, mdot_next));
  }
}

//! The coefficients of one step of Eq. 17b-d from v^n, m^k and mdot^k (dt the step): B, C and
//! S = sqrt(B^2 + K C), so that v^{n+1} = C / (B + S). B^2 + K C is computed as
//! (2 m^k/dt)^2 + 4 K (mdot^k v_j - m^k g) + 8 K (m^k/dt) v^n, its K^2 (v^n)^2 terms cancelled
//! by hand (docs/theory/derivation.md §5): v^n enters the square root linearly, which shortens the
//! chain of dependent operations that bounds a step's time.
struct ImplicitStep {
  double B, C, S;
  double v_next() const { return C / (B + S); }  // Eq. 17b, cancellation-free root
};
inline ImplicitStep implicit_step(const PaperModel& model, double v, double m_k, double mdot_k,
                                  double dt) {
  const double K = model.K;
  const double b = m_k / dt;                                         // kg/s
  const double C_rest = 4.0 * (mdot_k * model.v_j - m_k * model.g);  // C at v^n = 0 (N)
  return {2.0 * b + K * v,                                           // Eq. 17c
          C_rest + v * (4.0 * b - K * v),                            // Eq. 17d
          std::sqrt(4.0 * b * b + K * C_rest + 8.0 * K * b * v)};
}

//! The program's time, mass and mass flow at a node of the scheme.
struct ImplicitNode {
  double t, m, mass_flow;
};

//! One flight of Eq. 1a over the burn of `program` with N equal steps of the paper's scheme,
//! taken a step at a time (integrate_implicit takes them all; fly_together takes those of two
//! flights side by side).
//!
//! Eq. 17a as printed writes the drag as (K/4)(v^k)^2; with v^k = (v^n + v^{n+1})/2 the
//! consistent form is K (v^k)^2 = (K/4)(v^n + v^{n+1})^2 (docs/theory/derivation.md §5), which is
//! what Eq. 17b-d follow from and what is implemented. m^k and mdot^k are the averages of the
//! program's values at t^n and t^{n+1}. The positive root of Eq. 17b is taken in the
//! cancellation-free form v^{n+1} = C / (B + sqrt(B^2 + K C)). The altitude is the trapezoidal
//! integral of the velocities, second order like the scheme.
//!
//! `Program` provides burn_time(), mass(t) and mass_flow(t) (positive, kg/s); the flight keeps
//! references to the model, the program and the series, which must outlive it.
template <class Program>
class ImplicitFlight {
 public:
  //! @throw std::invalid_argument if intervals < 1.
  ImplicitFlight(const PaperModel& model, const Program& program, int intervals,
                 ImplicitSeries* series)
      : model_(model),
        program_(program),
        series_(series),
        intervals_(intervals),
        t_r_(program.burn_time()),
        dt_(t_r_ / intervals),
        m_prev_(program.mass(0.0)),
        mdot_prev_(program.mass_flow(0.0)) {
    if (intervals < 1)
      throw std::invalid_argument(
          fmt::format("the implicit scheme needs N >= 1, got {}", intervals));
    if (series_ != nullptr)
      series_->start(intervals_, m_prev_, mdot_prev_);
  }
  //! The flight keeps a reference to its program: a temporary one would not outlive it.
  ImplicitFlight(const PaperModel& model, const Program&& program, int intervals,
                 ImplicitSeries* series) = delete;

  bool done() const { return n_ == intervals_; }
  int intervals() const { return intervals_; }
  int steps_taken() const { return n_; }
  const Program& program() const { return program_; }

  //! The program at the end of the next step (not done()).
  ImplicitNode next_node() const {
    const double t_next = (n_ + 1 == intervals_) ? t_r_ : (n_ + 1) * dt_;
    const double m_next = program_.mass(t_next);
    return {t_next, m_next, mass_flow_of(program_, t_next, m_next)};
  }

  //! Step n -> n + 1 to `next`, which is next_node() (not done()).
  //! @throw PhysicsError if the velocity would become negative (thrust below weight).
  void step(const ImplicitNode& next) {
    const double m_k = 0.5 * (m_prev_ + next.m);
    const double mdot_k = 0.5 * (mdot_prev_ + next.mass_flow);
    const ImplicitStep step = implicit_step(model_, v_, m_k, mdot_k, dt_);
    const double v_next = step.v_next();
    check_implicit_step(step.C, v_next, next.t, next.m, next.mass_flow, mdot_k * model_.v_j);
    h_ += 0.5 * dt_ * (v_ + v_next);
    v_ = v_next;
    m_prev_ = next.m;
    mdot_prev_ = next.mass_flow;
    ++n_;
    if (series_ != nullptr)
      series_->push(next.t, next.m, next.mass_flow, v_, h_);
  }
  void step() { step(next_node()); }

  //! The remaining steps taken.
  void finish() {
    while (!done())
      step();
  }

  //! The state at the last step taken: (t_r, v_r, h_r) once done().
  BurnoutState burnout() const { return {t_r_, v_, h_}; }

 private:
  const PaperModel& model_;
  const Program& program_;
  ImplicitSeries* series_;
  int intervals_;
  double t_r_, dt_;
  int n_ = 0;
  double v_ = 0.0, h_ = 0.0;
  double m_prev_, mdot_prev_;
};

//! Integrates Eq. 1a over the burn of `program` with N equal steps of the paper's scheme
//! (ImplicitFlight); with `series`, its nodes too.
//! @throw PhysicsError if the velocity would become negative (thrust below weight).
template <class Program>
BurnoutState integrate_implicit(const PaperModel& model, const Program& program, int intervals,
                                ImplicitSeries* series = nullptr) {
  ImplicitFlight<Program> flight(model, program, intervals, series);
  flight.finish();
  return flight.burnout();
}

//! Two independent flights, each stepped as integrate_implicit steps it (the same states to
//! the bit), side by side: a step's time is bound by its chain of dependent operations (a
//! square root, then a division), and two chains in one loop share that time.
//! @throw PhysicsError as integrate_implicit.
template <class ProgramA, class ProgramB>
void fly_together(ImplicitFlight<ProgramA>& a, ImplicitFlight<ProgramB>& b) {
  while (!a.done() && !b.done()) {
    a.step();
    b.step();
  }
  a.finish();
  b.finish();
}

//! One program flown at 2n and at n intervals (an error estimate's pair), side by side as
//! fly_together, each as integrate_implicit would fly it: the coarse flight's nodes are every
//! other node of the fine one's (dt_n = 2 dt_2n exactly, so their times agree to the bit),
//! and the program's values there are computed once.
//! @throw std::invalid_argument unless both flights fly the same program object, have taken no
//! step, and fine has twice coarse's intervals; PhysicsError as integrate_implicit.
template <class Program>
void fly_halved(ImplicitFlight<Program>& fine, ImplicitFlight<Program>& coarse) {
  if (fine.intervals() != 2 * coarse.intervals() || &fine.program() != &coarse.program() ||
      fine.steps_taken() != 0 || coarse.steps_taken() != 0) {
    throw std::invalid_argument(fmt::format(
        "fly_halved needs one program's unflown flights at 2n and n intervals, got {} and {}",
        fine.intervals(), coarse.intervals()));
  }
  while (!fine.done()) {
    fine.step();
    const ImplicitNode shared = fine.next_node();
    fine.step(shared);
    coarse.step(shared);
  }
}

//! A constant-flow burn of the scheme and the derivatives of its burnout state with respect to
//! the mass flow.
struct ImplicitFlowSlope {
  BurnoutState burnout{};
  double dv_r_dmdot = 0;  //!< (m/s) per (kg/s)
  double dh_r_dmdot = 0;  //!< m per (kg/s)
};

//! integrate_implicit for ConstantFlowProgram(model, mass_flow), each step differentiated with
//! respect to the flow (forward sensitivities, docs/theory/derivation.md §5.1): the exact
//! derivative of the scheme's burnout state at this N, not an approximation of the ODE's. With
//! `series`, its nodes too (those of integrate_implicit, to the bit; the storage is reused).
//! @throw PhysicsError as integrate_implicit.
ImplicitFlowSlope constant_flow_implicit_slope(const PaperModel& model, double mass_flow,
                                               int intervals, ImplicitSeries* series = nullptr);

}  // namespace apogee
