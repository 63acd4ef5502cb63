// The peaks of a flight's loads (case/flight_limits.hpp, loads_of) never above what the flight
// reaches: a parabola refines a peak only where the load is smooth across its three samples,
// never across a kink of a thrust curve, of a Cd(Mach) table or of the atmosphere. Checked on
// synthetic series, on the M1670 (its curve's own peak), on a flat-top curve under a thrust
// bound just above it, and against a dense sampling of the same flights by a fixed-step RK4
// written here (motors, constant flow and constant q across Cd(Mach) kinks in U.S. 1976 air).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/units.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/models/equation_of_motion.hpp"

namespace apogee {
namespace {

const std::string kSource = APOGEE_SOURCE_DIR;

// A series of one phase with the thrust `y` at times `t` (the derived columns zero).
TimeSeries thrust_series(const std::vector<double>& t, const std::vector<double>& y) {
  TimeSeries s;
  for (std::size_t i = 0; i < t.size(); ++i)
    s.push("burn", t[i], 1.0, 1.0, y[i], 0.0, 0.0);
  s.a_m_s2 = s.mach = s.dynamic_pressure_Pa = s.drag_N = std::vector<double>(t.size(), 0.0);
  return s;
}

TEST(LoadPeaks, AKinkAtTheHighestSampleIsItsPeakNotAParabolaAcrossIt) {
  // T rises 4000 N/s to 2200 N at the row t = 0.15 s and falls 8000 N/s after it (the M1670's
  // peak), sampled at 0, 0.1, 0.15, 0.2 and 0.3 s. A polynomial through the samples peaks above
  // 2200 N, above anything the curve reaches; with the rows as kinks the peak is the row's
  // 2200 N. A kink between two samples (not one of them) cuts the piece too; kinks at the
  // first and the last of the three close the piece there: the parabola through them stands,
  // 2000 + 4000 d - 120000 d (d - 0.05) at d = t - 0.1 = 1/24 s: 2208 1/3 N.
  const std::vector<double> t = {0.0, 0.1, 0.15, 0.2, 0.3};
  const std::vector<double> y = {1800.0, 2000.0, 2200.0, 1800.0, 1000.0};
  TimeSeries s = thrust_series(t, y);
  EXPECT_GT(loads_of(s).thrust_N.value, 2200.0);
  s.kinks.time_s = t;
  const Peak kinked = loads_of(s).thrust_N;
  EXPECT_EQ(kinked.value, 2200.0);
  EXPECT_EQ(kinked.time_s, 0.15);
  s.kinks.time_s = {0.12};
  EXPECT_EQ(loads_of(s).thrust_N.value, 2200.0);
  s.kinks.time_s = {0.1, 0.2};
  EXPECT_NEAR(loads_of(s).thrust_N.value, 2200.0 + 25.0 / 3.0, 1e-9);
  EXPECT_NEAR(loads_of(s).thrust_N.time_s, 0.1 + 1.0 / 24.0, 1e-12);
}

TEST(LoadPeaks, MachAndAltitudeKinksCutTheRefinementOfEveryLoad) {
  // The same kind of samples as a dynamic pressure, the Mach number and the altitude rising
  // through them: a Cd(Mach) kink or an atmosphere kink between the largest sample's
  // neighbours leaves the largest sample; one outside all five samples leaves the refinement
  // as it is without kinks; one between a neighbour and the sample beyond it leaves a
  // refinement by the other side's samples.
  const std::vector<double> t = {0.0, 1.0, 2.0, 3.0, 4.0};
  TimeSeries s = thrust_series(t, std::vector<double>(t.size(), 0.0));
  s.dynamic_pressure_Pa = {1.0, 3.0, 4.0, 3.5, 2.0};
  s.mach = {0.5, 0.9, 1.1, 1.3, 1.4};
  s.h_m = {0.0, 900.0, 1900.0, 2950.0, 4000.0};
  const double refined = loads_of(s).dynamic_pressure_Pa.value;
  EXPECT_GT(refined, 4.0);
  s.kinks.mach = {1.2};
  EXPECT_EQ(loads_of(s).dynamic_pressure_Pa.value, 4.0);
  s.kinks.mach = {0.2, 2.0};
  EXPECT_EQ(loads_of(s).dynamic_pressure_Pa.value, refined);
  s.kinks.mach = {1.35};
  EXPECT_GT(loads_of(s).dynamic_pressure_Pa.value, 4.0);
  s.kinks.mach.clear();
  s.kinks.altitude_m = {1000.0};
  EXPECT_EQ(loads_of(s).dynamic_pressure_Pa.value, 4.0);
  s.kinks.altitude_m = {-500.0, 5000.0};
  EXPECT_EQ(loads_of(s).dynamic_pressure_Pa.value, refined);
}

TEST(LoadPeaks, TheCubicRefinementOfASmoothPeakIsWithinItsError) {
  // y = cos(t) sampled at unequal steps around its peak at t = 0.3: the lower of the two cubics
  // is within the fourth power of the step (h = 0.2 ... 0.3: 1/24 h^4 ~ 3e-4 at most, measured
  // far below) and not above the peak 1; the parabola through three samples errs by the step
  // cubed, and where only three samples are in the piece (kinks beyond them) it is the one used.
  const std::vector<double> t = {-0.3, -0.05, 0.2, 0.45, 0.7};
  std::vector<double> y;
  for (double x : t)
    y.push_back(std::cos(x - 0.3));
  TimeSeries s = thrust_series(t, y);
  const Peak cubic = loads_of(s).thrust_N;
  EXPECT_LE(cubic.value, 1.0);
  EXPECT_NEAR(cubic.value, 1.0, 3e-4);
  EXPECT_NEAR(cubic.time_s, 0.3, 0.05);
  s.kinks.time_s = {-0.1, 0.5};
  const Peak parabola = loads_of(s).thrust_N;
  EXPECT_NE(parabola.value, cubic.value);
  EXPECT_NEAR(parabola.value, 1.0, 1.0 / 6.0 * 0.25 * 0.25 * 0.25);
}

// ---- a dense, independent sampling of the same flights ---------------------------------------

struct DensePeaks {
  double thrust = 0, acceleration = 0, dynamic_pressure = 0, mach = 0;
  double thrust_t = 0, acceleration_t = 0, dynamic_pressure_t = 0, mach_t = 0;
};

// Thrust and mass flow at time t in the state x with the local conditions c.
using Law = std::function<Propulsion(double t, const AscentState& x, const LocalConditions& c)>;

// The loads (derived_columns: the formulas of the series) at every step of a classical RK4 with
// `per_piece` equal steps on each interval between `breaks` (the law smooth on each: the rows
// of a thrust curve, lift-off, burnout), then the coast at the dry mass by steps of `coast_dt`
// until v < 0; and where a step crosses a kink of the Cd(Mach) table or of the atmosphere, at
// the crossing too (bisection on a partial step), since a load may peak there. The largest
// value of each load over these points: what the flight reaches, from below, to O(dt^2) of its
// curvature on a smooth peak.
DensePeaks dense_peaks(const FlightModel& f, const Law& law, const std::vector<double>& breaks,
                       AscentState x, int per_piece, double coast_dt) {
  DensePeaks p;
  const LoadKinks kinks = load_kinks(f);
  auto look = [&](double t, const AscentState& y, bool burning) {
    const Propulsion u = burning ? law(t, y, local_conditions(f, y)) : coasting();
    const DerivedColumns d =
        derived_columns(f, false, y[kMass], u.thrust_N, y[kVelocity], y[kAltitude]);
    auto keep = [t](double value, double& peak, double& at) {
      if (std::isfinite(value) && value > peak) {
        peak = value;
        at = t;
      }
    };
    keep(u.thrust_N, p.thrust, p.thrust_t);
    keep(d.a_m_s2, p.acceleration, p.acceleration_t);
    keep(d.dynamic_pressure_Pa, p.dynamic_pressure, p.dynamic_pressure_t);
    keep(d.mach, p.mach, p.mach_t);
  };
  auto rate = [&](double t, const AscentState& y, bool burning) {
    const LocalConditions c = local_conditions(f, y);
    return ascent_rate(y, c, burning ? law(t, y, c) : coasting());
  };
  auto rk4 = [&](double t, const AscentState& y, double dt, bool burning) -> AscentState {
    const AscentState k1 = rate(t, y, burning);
    const AscentState k2 = rate(t + dt / 2, y + dt / 2 * k1, burning);
    const AscentState k3 = rate(t + dt / 2, y + dt / 2 * k2, burning);
    const AscentState k4 = rate(t + dt, y + dt * k3, burning);
    return y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  auto mach = [&](const AscentState& y) {
    return y[kVelocity] / f.atmosphere->at(y[kAltitude]).speed_of_sound_m_s;
  };
  // Looks at the crossings of `level` by g between y0 (at t) and y1 (at t + dt).
  auto crossings = [&](const std::vector<double>& levels, auto g, double t, const AscentState& y0,
                       const AscentState& y1, double dt, bool burning) {
    for (double level : levels) {
      if ((g(y0) - level) * (g(y1) - level) >= 0.0)
        continue;
      double lo = 0.0, hi = dt;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((g(rk4(t, y0, mid, burning)) - level) * (g(y0) - level) > 0.0 ? lo : hi) = mid;
      }
      look(t + lo, rk4(t, y0, lo, burning), burning);
    }
  };
  auto step = [&](double t, double dt, bool burning) {
    const AscentState next = rk4(t, x, dt, burning);
    crossings(kinks.mach, mach, t, x, next, dt, burning);
    crossings(
        kinks.altitude_m, [](const AscentState& y) { return y[kAltitude]; }, t, x, next, dt,
        burning);
    x = next;
  };
  for (std::size_t i = 1; i < breaks.size(); ++i) {
    const double dt = (breaks[i] - breaks[i - 1]) / per_piece;
    for (int n = 0; n < per_piece; ++n) {
      const double t = breaks[i - 1] + n * dt;
      look(t, x, true);
      step(t, dt, true);
      // A load's peak at a row: looked at from the side that ends there too.
      if (n + 1 == per_piece)
        look(breaks[i], x, true);
    }
  }
  x[kMass] = f.m_r;
  for (double t = breaks.back(); x[kVelocity] > 0.0; t += coast_dt) {
    look(t, x, false);
    step(t, coast_dt, false);
  }
  return p;
}

// Each load against the dense sampling: never above it by more than `above` (relative: the
// parabola's own error on a smooth peak, and the integrators' difference), and not below it
// by more than `below` (the largest sample of a peak between samples).
void expect_within(const FlightLoads& l, const DensePeaks& d, double above, double below,
                   const std::string& what) {
  struct Load {
    const char* name;
    Peak peak;
    double dense, dense_t;
  };
  for (const Load& k :
       {Load{"thrust", l.thrust_N, d.thrust, d.thrust_t},
        Load{"acceleration", l.acceleration_m_s2, d.acceleration, d.acceleration_t},
        Load{"dynamic pressure", l.dynamic_pressure_Pa, d.dynamic_pressure, d.dynamic_pressure_t},
        Load{"mach", l.mach, d.mach, d.mach_t}}) {
    const char* name = k.name;
    const double load = k.peak.value, dense = k.dense;
    if (std::isnan(load) && dense == 0.0)
      continue;  // no speed of sound: no Mach number
    std::printf("%s %s: loads %.10g at %.6g s, dense %.10g at %.6g s (%+.2e)\n", what.c_str(), name,
                load, k.peak.time_s, dense, k.dense_t, load / dense - 1);
    EXPECT_LE(load, dense * (1 + above)) << what << " " << name;
    EXPECT_GE(load, dense * (1 - below)) << what << " " << name;
  }
}

// The rows of the motor's curve stretched by s from lift-off on: the breaks of its flight.
std::vector<double> motor_breaks(const Motor& motor, double s, double liftoff_s) {
  std::vector<double> b = {liftoff_s};
  for (double t : motor.curve.times()) {
    if (s * t > liftoff_s)
      b.push_back(s * t);
  }
  return b;
}

DensePeaks dense_motor(const CaseSpec& c, double s, double liftoff_s) {
  const FlightModel f = flight_model(c);
  const Motor& motor = *c.motor;
  const double m_l = f.m_o - (motor.propellant_mass_kg - motor.propellant_left_kg(liftoff_s, s));
  const Law law = [&](double t, const AscentState&, const LocalConditions& lc) {
    return constant_thrust(motor.curve.thrust(t / s) / s, lc);
  };
  return dense_peaks(f, law, motor_breaks(motor, s, liftoff_s), AscentState(0.0, 0.0, m_l), 2000,
                     1e-3);
}

TEST(LoadPeaks, TheM1670PeaksAtItsCurvesRowAndWithinADenseSampling) {
  // configs/motor_m1670.json: the thrust peaks at the curve's row (2200 N at 0.15 s), the
  // acceleration there too (the thrust's slope turns from +4000 to -8000 N/s); q and Mach peak
  // inside a row interval (smooth: refined). The dense sampling (2000 RK4 steps a row interval,
  // at most 5e-4 s at this scale: a smooth peak read within 1/2 |y''| dt^2 ~ 3e-8 of q, RK4's
  // error ~dt^4 far below) against the loads of the motor as it is and at its best scale: above
  // it by at most 1e-6 (thrust and acceleration equal at the row; measured 1e-15), below by at
  // most 2e-3 (the cubics on q's and Mach's smooth peaks, measured 4.3e-6 and below).
  const Spec spec = Spec::from_file(kSource + "/configs/motor_m1670.json");
  const CaseSpec& c = spec.at(0).spec;
  const MotorResult r = *solve_case(c).thrust_curve();
  EXPECT_EQ(r.as_is_loads.thrust_N.value, c.motor->curve.peak_thrust_N());
  EXPECT_EQ(r.as_is_loads.thrust_N.value, 2200.0);
  EXPECT_EQ(r.as_is_loads.thrust_N.time_s, 0.15);
  EXPECT_EQ(r.as_is_loads.acceleration_m_s2.time_s, 0.15);
  expect_within(r.as_is_loads, dense_motor(c, 1.0, r.as_is.liftoff_time_s), 1e-6, 2e-3,
                "M1670 as it is");
  const double s = r.best_time_scale;
  EXPECT_NEAR(r.best_loads.thrust_N.value, 2200.0 / s, 1e-12 * 2200.0 / s);
  expect_within(r.best_loads, dense_motor(c, s, r.best.liftoff_time_s), 1e-6, 2e-3,
                "M1670 at its best scale");
}

TEST(LoadPeaks, AFlatTopCurveBreaksNoThrustBoundJustAboveIt) {
  // A 1000 N flat-top curve (ramps of 0.1 s) under a thrust bound of 1000.3 N: the top's first
  // row was the highest sample and the parabola across its kink peaked above 1000.3 N, so the
  // motor was said to break the bound. Its peak is 1000 N and it breaks nothing; under a bound
  // of 999 N it does break it.
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "flat_top";
  std::filesystem::create_directories(dir);
  const std::string curve = (dir / "flat_top.csv").string();
  std::ofstream(curve) << "time_s,thrust_N\n0,0\n0.1,1000\n2,1000\n2.1,0\n";
  auto solve = [&](double bound_N) {
    const double m_o = 20.0 + 3.0, w = m_o * units::kStandardGravity;
    const Spec s =
        Spec::from_text(fmt::format(R"({{"vehicle": {{"dry_mass_kg": 20, "diameter_m": 0.1,
                     "drag_coefficient": 0.5}}, "engine": {{"thrust_curve": "{}",
                     "propellant_mass_kg": 1, "motor_mass_kg": 3,
                     "max_thrust_to_weight": {:.17g}}},
                     "atmosphere": {{"density_kg_m3": 1.225}}}})",
                                    curve, bound_N / w),
                        "flat-top test");
    return *solve_case(s.at(0).spec).thrust_curve();
  };
  const MotorResult within = solve(1000.3);
  EXPECT_EQ(within.as_is_loads.thrust_N.value, 1000.0);
  EXPECT_TRUE(within.as_is_broken_limits.empty());
  const MotorResult above = solve(999.0);
  EXPECT_EQ(above.as_is_broken_limits, std::vector<std::string>{"engine.max_thrust_to_weight"});
}

TEST(LoadPeaks, ProgramsAcrossCdMachKinksWithinADenseSampling) {
  // tests/regression/cd_mach_nozzle (Cd(Mach) kinks at Mach 0.8, 1.2 and 3, a nozzle, U.S. 1976
  // from 1500 m: layer kinks at 11 and 20 km) and configs/us1976.json at r = 4: the loads of
  // the constant-flow and the constant-q optima against the dense sampling of the same burn
  // (20000 RK4 steps to the flight's burnout, dt ~ 2e-3 s: a smooth peak read within ~1e-8).
  // Above by at most 1e-6 (the cubics' error on smooth peaks, and the integrators' difference:
  // measured 1e-8), below by at most 5e-3 (a peak at a kink between two accepted steps is their
  // larger sample: the thrust and the acceleration of constant q at Mach 1.2, 2.2e-4 and
  // 9.8e-5; q at the tropopause, 1.4e-4; the Mach number among the upper air's rows, where the
  // steps are seconds long, 2.5e-3).
  for (const std::string& file :
       {kSource + "/tests/regression/cd_mach_nozzle/spec.json", kSource + "/configs/us1976.json",
        kSource + "/configs/goddard_cops.json",
        kSource + "/tests/regression/exponential/spec.json"}) {
    const Spec spec = Spec::from_file(file);
    const CaseSpec& c = spec.at(0).spec;
    const FlightModel f = flight_model(c);
    const CaseResult r =
        solve_case(c, {}, StrategySet::of({Strategy::kConstantQ, Strategy::kConstantMdot}));
    for (bool cq : {true, false}) {
      const StrategyOptimum& o = cq ? *r.constant_q() : *r.constant_mdot();
      const double x = o.decision;
      const Law law = [&](double, const AscentState& y, const LocalConditions& lc) {
        return cq ? constant_q_throttle(x, y, lc) : constant_mass_flow(x, lc);
      };
      const DensePeaks d = dense_peaks(f, law, {0.0, o.trajectory.burn_time_s},
                                       AscentState(0.0, 0.0, f.m_o), 20000, 1e-2);
      expect_within(o.loads, d, 1e-6, 5e-3,
                    fmt::format("{} {}", file.substr(kSource.size()), cq ? "constant q" : "flow"));
    }
  }
}

}  // namespace
}  // namespace apogee
