// Motors (models/motor.hpp, io/motor_file.hpp, solvers/motor_flight.hpp, the thrust_curve
// strategy): two public RASP curves (tests/data/motors/SOURCES.md) read and flown, against an
// independent integration written here (its own file reader, interpolation, pad hold and a
// fixed-step RK4), the best time scale against a scan, the pad hold against a root of
// T(t) = m(t) g found here by bisection.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/motor_file.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/models/liftoff.hpp"
#include "apogee/models/us1976.hpp"
#include "apogee/solvers/motor_flight.hpp"

namespace apogee {
namespace {

const std::string kMotors = std::string(APOGEE_SOURCE_DIR) + "/tests/data/motors/";

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

MotorFile eng(const std::string& name) {
  return parse_motor_file(file_text(kMotors + name), "eng", name);
}

// ---- an independent reference: rows, thrust, pad hold and RK4 written here -------------------

struct RefMotor {
  std::vector<double> t, f;  // rows, (0, 0) in front when the file starts later
  double m_p = 0, m_total = 0;
};

RefMotor ref_motor(const std::string& name) {
  RefMotor m;
  std::ifstream in(kMotors + name);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos ||
        line[line.find_first_not_of(" ")] == ';')
      continue;
    std::istringstream s(line);
    if (header) {
      std::string name_, delays, maker;
      double d, l;
      s >> name_ >> d >> l >> delays >> m.m_p >> m.m_total >> maker;
      header = false;
      continue;
    }
    double t, f;
    s >> t >> f;
    if (m.t.empty() && t > 0) {
      m.t.push_back(0);
      m.f.push_back(0);
    }
    m.t.push_back(t);
    m.f.push_back(f);
  }
  return m;
}

double ref_thrust(const RefMotor& m, double t) {
  for (std::size_t i = 1; i < m.t.size(); ++i) {
    if (t >= m.t[i - 1] && t <= m.t[i])
      return m.f[i - 1] + (m.f[i] - m.f[i - 1]) * (t - m.t[i - 1]) / (m.t[i] - m.t[i - 1]);
  }
  return 0.0;
}

double ref_impulse(const RefMotor& m) {
  double I = 0;
  for (std::size_t i = 1; i < m.t.size(); ++i)
    I += 0.5 * (m.f[i] + m.f[i - 1]) * (m.t[i] - m.t[i - 1]);
  return I;
}

struct RefRocket {
  double dry_kg, diameter_m, cd, g;
  // density at altitude h (constant air when `us1976` is false)
  bool us1976 = false;
  double rho0 = 1.225;
  double rho(double h) const { return us1976 ? us1976_air(h).density_kg_m3 : rho0; }
};

struct RefFlight {
  double liftoff_s, burnout_v, burnout_h, apogee_m;
};

// x = (h, v, m); RK4 with `n` equal steps on each row interval after lift-off, then the coast by
// RK4 at 1 ms steps with the apogee from the last step's quadratic in time.
RefFlight ref_fly(const RefMotor& mo, const RefRocket& r, int n) {
  const double c = ref_impulse(mo) / mo.m_p;
  const double S = M_PI * r.diameter_m * r.diameter_m / 4;
  const double m_o = r.dry_kg + mo.m_total;
  // the pad: the mass is m_o - (impulse so far) / c, exact for the linear thrust
  auto impulse_to = [&](double t) {
    double I = 0;
    for (std::size_t i = 1; i < mo.t.size() && mo.t[i - 1] < t; ++i) {
      const double b = std::min(t, mo.t[i]);
      I += 0.5 * (mo.f[i - 1] + ref_thrust(mo, b)) * (b - mo.t[i - 1]);
    }
    return I;
  };
  auto excess = [&](double t) { return ref_thrust(mo, t) - (m_o - impulse_to(t) / c) * r.g; };
  double lo = 0, hi = 0;
  for (double t = 0; t <= mo.t.back(); t += 1e-5) {  // first sample above the weight
    if (excess(t) > 0) {
      hi = t;
      break;
    }
    lo = t;
  }
  for (int k = 0; k < 200 && hi > 0; ++k) {  // bisection to round-off
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? hi : lo) = mid;
  }
  const double t_l = hi;
  auto rate = [&](double t, const std::array<double, 3>& x, bool burn) {
    const double T = burn ? ref_thrust(mo, t) : 0.0;
    const double D = 0.5 * r.rho(x[0]) * r.cd * S * x[1] * std::abs(x[1]);
    return std::array<double, 3>{x[1], (T - D - x[2] * r.g) / x[2], -T / c};
  };
  auto step = [&](double t, std::array<double, 3>& x, double dt, bool burn) {
    auto add = [](std::array<double, 3> a, const std::array<double, 3>& b, double s) {
      for (int i = 0; i < 3; ++i)
        a[i] += s * b[i];
      return a;
    };
    const auto k1 = rate(t, x, burn);
    const auto k2 = rate(t + dt / 2, add(x, k1, dt / 2), burn);
    const auto k3 = rate(t + dt / 2, add(x, k2, dt / 2), burn);
    const auto k4 = rate(t + dt, add(x, k3, dt), burn);
    for (int i = 0; i < 3; ++i)
      x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  };
  std::array<double, 3> x{0, 0, m_o - impulse_to(t_l) / c};
  double t = t_l;
  for (std::size_t i = 1; i < mo.t.size(); ++i) {
    if (mo.t[i] <= t)
      continue;
    const double dt = (mo.t[i] - t) / n;
    for (int k = 0; k < n; ++k)
      step(t + k * dt, x, dt, true);
    t = mo.t[i];
  }
  RefFlight out{t_l, x[1], x[0], 0};
  const double dt = 1e-3;
  for (;;) {
    std::array<double, 3> prev = x;
    step(t, x, dt, false);
    t += dt;
    if (x[1] <= 0) {  // v(t) ~ linear over the step: h at v = 0 from h, v and the mean decel
      const double a = (x[1] - prev[1]) / dt;
      out.apogee_m = prev[0] - prev[1] * prev[1] / (2 * a);
      return out;
    }
  }
}

// The spec of a rocket on a motor of tests/data/motors/.
Spec motor_spec(const std::string& motor, const std::string& vehicle, const std::string& air) {
  return Spec::from_text(fmt::format(R"({{"vehicle": {{{}}}, "engine": {{"thrust_curve": "{}"}},
                                          "atmosphere": {{{}}}, "gravity_m_s2": 9.80665}})",
                                     vehicle, kMotors + motor, air),
                         "motor test");
}

constexpr const char* kSeaLevel = R"("density_kg_m3": 1.225)";

// One case: a rocket of `dry` kg without its motor, diameter d, drag coefficient cd.
CaseSpec rocket(const std::string& motor, double dry, double d, double cd,
                const std::string& air = kSeaLevel) {
  return motor_spec(motor,
                    fmt::format(R"("dry_mass_kg": {}, "diameter_m": {}, "drag_coefficient": {})",
                                dry, d, cd),
                    air)
      .at(0)
      .spec;
}

// ---- the curve and the files -------------------------------------------------------------------

TEST(ThrustCurve, ImpulseIsTheExactIntegralOfTheLinearCurve) {
  // Gauss-Kronrod (15 nodes, exact for the linear pieces) on each row interval of thrust(),
  // summed, against impulse(); and against the trapezoid sum of SOURCES.md (1012.958 N s, with
  // the (0, 0) row in front) computed by a separate script.
  const ThrustCurve c = eng("Cesaroni_J360.eng").curve;
  ASSERT_EQ(c.times().front(), 0.0);  // the (0, 0) row put in front of a curve at 0.017 s
  EXPECT_EQ(c.thrusts().front(), 0.0);
  double I = 0;
  for (std::size_t i = 1; i < c.times().size(); ++i) {
    I += boost::math::quadrature::gauss_kronrod<double, 15>::integrate(
        [&](double t) { return c.thrust(t); }, c.times()[i - 1], c.times()[i], 0);
    EXPECT_NEAR(c.impulse(c.times()[i]), I, 1e-11 * I);
  }
  EXPECT_NEAR(c.total_impulse_Ns(), I, 1e-11 * I);
  EXPECT_NEAR(c.total_impulse_Ns(), 1012.958, 5e-4);
  // Linear between rows, zero before 0 and after the last row, the rows themselves exact.
  EXPECT_DOUBLE_EQ(c.thrust(0.0085), 560.653 / 2);
  EXPECT_DOUBLE_EQ(c.thrust(1.163), 400.973);
  EXPECT_DOUBLE_EQ(c.thrust(2.975), 0.0);
  EXPECT_EQ(c.thrust(3.0), 0.0);
  EXPECT_EQ(c.thrust(-1.0), 0.0);
  EXPECT_NEAR(c.impulse(0.5 * (0.85 + 1.163)),
              c.impulse(0.85) + 0.5 * (397.425 + c.thrust(1.0065)) * (1.0065 - 0.85), 1e-12);
}

TEST(MotorFile, ReadsBothPublicCurves) {
  const MotorFile m = eng("Cesaroni_M1670.eng");
  EXPECT_EQ(m.name, "M1670-BS");
  EXPECT_EQ(m.maker, "CTI");
  EXPECT_EQ(*m.propellant_mass_kg, 3.101);
  EXPECT_EQ(*m.total_mass_kg, 5.231);
  EXPECT_EQ(m.curve.times().size(), 16u);                   // starts at 0: no row put in front
  EXPECT_NEAR(m.curve.total_impulse_Ns(), 6026.350, 5e-4);  // SOURCES.md
  const MotorFile j = eng("Cesaroni_J360.eng");
  EXPECT_EQ(j.name, "J360SM");
  EXPECT_EQ(j.curve.times().size(), 20u);
  // A CSV of the same rows reads to the same curve.
  std::string csv = "time_s,thrust_N\n# a comment\n";
  for (std::size_t i = 0; i < m.curve.times().size(); ++i)
    csv += fmt::format("{},{}\n", m.curve.times()[i], m.curve.thrusts()[i]);
  const MotorFile c = parse_motor_file(csv, "csv", "dir/m.csv");
  EXPECT_EQ(c.name, "m.csv");
  EXPECT_FALSE(c.is_eng());
  EXPECT_EQ(c.curve.total_impulse_Ns(), m.curve.total_impulse_Ns());
}

TEST(MotorFile, AByteOrderMarkIsSkippedANulByteAndANonUtf8NameAreNamed) {
  // An Excel export starts with the UTF-8 byte-order mark EF BB BF: the same motor as without
  // it, in both formats (the .eng's name without the mark). A NUL byte is no text: refused with
  // its line and its byte offset in the file (the mark counted). A name the outputs would print
  // that is not UTF-8 (a Latin-1 "é" is the single byte E9) is refused with the line.
  const std::string text = file_text(kMotors + "Cesaroni_M1670.eng");
  const MotorFile plain = parse_motor_file(text, "eng", "m.eng");
  const MotorFile marked = parse_motor_file("\xEF\xBB\xBF" + text, "eng", "m.eng");
  EXPECT_EQ(marked.name, "M1670-BS");
  EXPECT_EQ(marked.curve.thrusts(), plain.curve.thrusts());
  const std::string csv = "time_s,thrust_N\n0,0\n0.1,100\n1,100\n";
  EXPECT_EQ(parse_motor_file("\xEF\xBB\xBF" + csv, "csv", "m.csv").curve.times(),
            parse_motor_file(csv, "csv", "m.csv").curve.times());
  auto refusal = [](const std::string& t, const char* format, const char* shown) {
    try {
      parse_motor_file(t, format, shown);
    } catch (const SpecError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal("\xEF\xBB\xBFtime_s,thrust_N\n0,0\n0.1,1" + std::string(1, '\0') + "0\n", "csv",
                    "m.csv"),
            "m.csv:3: a NUL byte at byte offset 28: a motor file is text");
  EXPECT_EQ(refusal("M1670-Caf\xE9 75 757 0 3.101 5.231 CTI\n0 0\n1 10\n", "eng", "m.eng"),
            "m.eng:1: the motor's name (the header's first field) is not UTF-8 text (byte 0xE9 "
            "after \"M1670-Caf\"): save the file as UTF-8");
  EXPECT_EQ(
      refusal(csv, "csv", "dir/m\xE9.csv"),
      "dir/m\xE9.csv: the file's name (a CSV motor's name) is not UTF-8 text (byte 0xE9 after "
      "\"m\"): save the file as UTF-8");
  // A name in UTF-8 ("é" is C3 A9) and a Latin-1 comment line (never printed) are fine.
  EXPECT_EQ(parse_motor_file("; by J\xFCrgen\nCaf\xC3\xA9 75 757 0 3.101 5.231 CTI\n0 0\n1 10\n",
                             "eng", "m.eng")
                .name,
            "Caf\xC3\xA9");
}

// ---- the flight ----------------------------------------------------------------------------

TEST(MotorFlight, AgreesWithAnIndependentIntegrationInConstantAndStandardAir) {
  // Both motors, a light and a draggy rocket, constant sea-level air and U.S. 1976 air. The
  // reference: RK4 at 4000 steps per row interval (dt <= 1e-4 s, error ~ dt^4 far below 1e-9),
  // the coast at 1 ms steps with the apogee from the last step (v linear in t over 1 ms: error
  // ~ v' dt^2 / 8 ~ 1e-8 m). The Dormand-Prince flight at rtol 1e-10 carries ~1e-10 relative
  // error per step: ~4e-7 m on a 4 km apogee. Measured gaps: 3e-8 m apogee, 4e-9 m and 2e-9 m/s
  // at burnout; the tolerances (1e-6 m, 1e-7) sit above both errors.
  struct Case {
    const char* motor;
    double dry, d, cd;
    bool us1976;
  };
  for (const Case& k : {Case{"Cesaroni_M1670.eng", 12, 0.102, 0.45, false},
                        Case{"Cesaroni_M1670.eng", 12, 0.102, 0.45, true},
                        Case{"Cesaroni_J360.eng", 2, 0.1, 0.6, false},
                        Case{"Cesaroni_J360.eng", 2, 0.1, 0.6, true}}) {
    const std::string air = k.us1976 ? R"("model": "us1976")" : kSeaLevel;
    const CaseSpec c = rocket(k.motor, k.dry, k.d, k.cd, air);
    const MotorFlight f = fly_motor(flight_model(c), *c.motor, 1.0, adaptive_settings(c));
    RefRocket rocket{k.dry, k.d, k.cd, 9.80665, k.us1976};
    const RefFlight ref = ref_fly(ref_motor(k.motor), rocket, 4000);
    const std::string what = fmt::format("{} us1976 {}", k.motor, k.us1976);
    EXPECT_NEAR(f.liftoff_time_s, ref.liftoff_s, 1e-9) << what;
    EXPECT_NEAR(f.trajectory.burnout_velocity_m_s, ref.burnout_v, 1e-7) << what;
    EXPECT_NEAR(f.trajectory.burnout_altitude_m, ref.burnout_h, 1e-7) << what;
    EXPECT_NEAR(f.trajectory.apogee_m, ref.apogee_m, 1e-6) << what;
    EXPECT_EQ(f.trajectory.burn_time_s, c.motor->curve.burn_time_s());
  }
}

TEST(MotorFlight, HoldsOnThePadUntilTheThrustExceedsTheWeight) {
  // A 100 kg rocket on the M1670 (weight 1032 N): the curve passes it on its rise from 100 N at
  // 0.055 s to 1500 N at 0.092 s; the lift-off time is the root of T(t) = m(t) g (bisection in
  // ref_fly), the pad rows of the series are at rest, their mass burnt by the impulse so far.
  const CaseSpec c = rocket("Cesaroni_M1670.eng", 100, 0.2, 0.5);
  std::vector<FlightSample> samples;
  const MotorFlight f = fly_motor(flight_model(c), *c.motor, 1.0, adaptive_settings(c), &samples);
  const RefFlight ref = ref_fly(ref_motor("Cesaroni_M1670.eng"), {100, 0.2, 0.5, 9.80665}, 1000);
  EXPECT_GT(f.liftoff_time_s, 0.055);
  EXPECT_LT(f.liftoff_time_s, 0.092);
  EXPECT_NEAR(f.liftoff_time_s, ref.liftoff_s, 1e-12);
  int pad = 0;
  for (const FlightSample& s : samples) {
    if (std::string(s.phase) != "pad")
      continue;
    ++pad;
    EXPECT_EQ(s.v_m_s, 0.0);
    EXPECT_EQ(s.h_m, 0.0);
    EXPECT_LE(s.thrust_N, s.m_kg * 9.80665);
    EXPECT_NEAR(s.m_kg, c.launch_mass_kg - c.motor->curve.impulse(s.t_s) / c.jet_velocity_m_s,
                1e-12);
  }
  EXPECT_EQ(pad, 2);  // the rows at 0 and 0.055 s; the lift-off starts the burn
  EXPECT_STREQ(samples[static_cast<std::size_t>(pad)].phase, "burn");
  EXPECT_EQ(samples[static_cast<std::size_t>(pad)].t_s, f.liftoff_time_s);
  EXPECT_NEAR(f.trajectory.apogee_m, ref.apogee_m, 1e-6);
}

TEST(MotorFlight, ClearErrorsWhenTheMotorCannotFlyTheRocket) {
  // 60 kg on the J360 (peak 560.7 N < 588 N): never lifts off. 45 kg: lifts off on the
  // ignition spike (560 N > 441 N), then the thrust falls to 287 N: it falls back.
  const CaseSpec heavy = rocket("Cesaroni_J360.eng", 60, 0.1, 0.5);
  const CaseSpec spike = rocket("Cesaroni_J360.eng", 45, 0.1, 0.5);
  EXPECT_THROW(fly_motor(flight_model(heavy), *heavy.motor, 1.0, adaptive_settings(heavy)),
               LiftoffError);
  try {
    fly_motor(flight_model(spike), *spike.motor, 1.0, adaptive_settings(spike));
    FAIL() << "expected FallBackError";
  } catch (const FallBackError& e) {
    EXPECT_NE(std::string(e.what()).find("falls back after lift-off"), std::string::npos);
  }
}

TEST(MotorStrategy, BestTimeScaleIsTheMaximumOfAScan) {
  // A draggy rocket on the J360 (the optimum is a slower burn, s ~ 4.4): a scan of 401 scales
  // log-spaced over [1, 10] (a step of 0.58 %) brackets the maximum; the search's apogee is at
  // least the scan's best, and its scale within one scan step of the scan's.
  const CaseSpec c = rocket("Cesaroni_J360.eng", 2, 0.1, 0.6);
  const CaseResult r = solve_case(c);
  ASSERT_TRUE(r.thrust_curve());
  const MotorResult& m = *r.thrust_curve();
  const FlightModel model = flight_model(c);
  double best_s = 0, best_h = 0;
  const int n = 400;
  for (int i = 0; i <= n; ++i) {
    const double s = std::pow(10.0, static_cast<double>(i) / n);
    const double h = fly_motor(model, *c.motor, s, adaptive_settings(c)).trajectory.apogee_m;
    if (h > best_h) {
      best_h = h;
      best_s = s;
    }
  }
  EXPECT_FALSE(m.search.result.on_bound());
  EXPECT_GT(best_s, 1.1);
  EXPECT_LT(best_s, 9.0);
  EXPECT_GE(m.best.trajectory.apogee_m, best_h - 1e-6);
  EXPECT_NEAR(std::log(m.search.result.x), std::log(best_s), std::log(10.0) / n);
  // The burn time scales with s, the impulse does not; the motor as it is flies s = 1.
  EXPECT_NEAR(m.best.trajectory.burn_time_s, m.search.result.x * 2.975, 1e-12);
  EXPECT_EQ(m.as_is.trajectory.apogee_m,
            fly_motor(model, *c.motor, 1.0, adaptive_settings(c)).trajectory.apogee_m);
  // The optimal program on the same propellant and c does at least as well as any burn of it.
  ASSERT_TRUE(r.optimal());
  EXPECT_GT(r.optimal()->trajectory.apogee_m, m.best.trajectory.apogee_m);
}

TEST(MotorSpec, TheMotorSetsTheMassesAndTheExhaustVelocity) {
  const CaseSpec c = rocket("Cesaroni_M1670.eng", 12, 0.102, 0.45);
  ASSERT_TRUE(c.motor);
  EXPECT_DOUBLE_EQ(c.launch_mass_kg, 12 + 5.231);
  EXPECT_DOUBLE_EQ(c.dry_mass_kg, 12 + 5.231 - 3.101);
  EXPECT_NEAR(c.jet_velocity_m_s, 6026.350 / 3.101, 1e-3);
  EXPECT_TRUE(c.is_paper_model());  // constant air: the other strategies are the paper's
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

// ---- the other ways to give the exhaust --------------------------------------------------------

const std::vector<std::string> kChamberKeys = {"engine.chamber_temperature_K",
                                               "engine.chamber_pressure_atm", "engine.gamma",
                                               "engine.gas_constant_J_kgK"};

TEST(EngineSpec, SpecificImpulseGivesTheJetVelocity) {
  // c = Isp g0 with g0 = 9.80665 m/s^2 (exact): 250 s -> 2451.6625 m/s.
  const Spec s = Spec::paper_default({"engine.isp_s=250"}, kChamberKeys);
  EXPECT_DOUBLE_EQ(s.at(0).spec.jet_velocity_m_s, 2451.6625);
  EXPECT_FALSE(s.at(0).spec.chamber);
  EXPECT_TRUE(s.notes().empty());
}

TEST(EngineSpec, MolarMassGivesTheGasConstant) {
  // Products of M = 22 kg/kmol: R = 8314.462618 / 22 = 377.93 J/(kg K); the ideal expansion
  // v = sqrt(2 gamma / (gamma - 1) R T_c (1 - (p_a / p_c)^((gamma - 1) / gamma))) by hand, at
  // the paper's chamber (2500 K, 100 atm) to 1 atm, gamma 1.2.
  const Spec s = Spec::paper_default({"engine.molar_mass_kg_kmol=22", "engine.gamma=1.2"},
                                     {"engine.gas_constant_J_kgK"});
  const double R = 8314.462618 / 22, g = 1.2;
  const double v = std::sqrt(2 * g / (g - 1) * R * 2500 * (1 - std::pow(0.01, (g - 1) / g)));
  EXPECT_NEAR(s.at(0).spec.jet_velocity_m_s, v, 1e-12 * v);
  EXPECT_NEAR(s.at(0).spec.chamber->gas_constant_J_kgK, R, 1e-15 * R);
  EXPECT_TRUE(s.notes().empty());
  // Air's defaults for the products instead: 1917 m/s, 22 % below these products' 2465 m/s,
  // and a note that says so.
  const Spec air = Spec::paper_default({}, {"engine.gamma", "engine.gas_constant_J_kgK"});
  ASSERT_EQ(air.notes().size(), 1u);
  EXPECT_NE(air.notes()[0].find("assumed to be air (gamma 1.4, R 287.05 J/(kg K))"),
            std::string::npos);
  EXPECT_TRUE(Spec::paper_default().notes().empty());
}

}  // namespace
}  // namespace apogee
