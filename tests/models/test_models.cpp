// The models behind the flight-model interfaces (atmosphere, gravity, thrust, drag coefficient):
// each reduces to the paper's constant in its limit, and a flight with it reduces likewise.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "apogee/core/units.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/models/drag.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/models/gravity.hpp"
#include "apogee/models/thrust.hpp"
#include "apogee/solvers/adaptive_flight.hpp"

namespace apogee {
namespace {

constexpr double kAtm = units::kPascalPerAtmosphere;
const ChamberState kChamber{2500.0, 100.0 * kAtm, 1.4, 287.05};

// The paper's vehicle (mass ratio 4) as a FlightModel with the paper's constant parts.
FlightModel paper_flight() {
  const Spec spec = Spec::paper_default({"vehicle.mass_ratio=4"});
  return flight_model(spec.at(0).spec);
}

double apogee_of(const FlightModel& f, BurnProgram p, double x) {
  AdaptiveSettings s;
  s.rtol = 1e-11;
  s.atol = 1e-9;
  return fly_adaptive(f, p, x, s).apogee_m;
}

TEST(Gravity, InverseSquareLaw) {
  const InverseSquareGravity g(9.8, 6.4e6);
  EXPECT_DOUBLE_EQ(g.at(0.0), 9.8);
  EXPECT_DOUBLE_EQ(g.at(6.4e6), 9.8 / 4.0);
  const InverseSquareGravity shifted(9.8, 6.4e6, 1000.0);
  EXPECT_DOUBLE_EQ(shifted.at(500.0), g.at(1500.0));
  EXPECT_THROW(InverseSquareGravity(-1.0, 6.4e6), std::invalid_argument);
}

TEST(Gravity, HugeRadiusReproducesConstantGravity) {
  const InverseSquareGravity g(units::kStandardGravity, 1e15);
  EXPECT_NEAR(g.at(1e5) / units::kStandardGravity, 1.0, 1e-9);
  FlightModel f = paper_flight();
  const double constant = apogee_of(f, BurnProgram::kConstantFlow, 6.18);
  f.gravity = std::make_shared<InverseSquareGravity>(units::kStandardGravity, 1e15);
  EXPECT_NEAR(apogee_of(f, BurnProgram::kConstantFlow, 6.18) / constant, 1.0, 1e-8);
}

TEST(Atmosphere, HugeScaleHeightReproducesConstantAir) {
  FlightModel f = paper_flight();
  const AirState sea = f.atmosphere->at(0.0);
  const ExponentialAtmosphere e(sea, 1e15);
  EXPECT_NEAR(e.at(5e4).density_kg_m3 / sea.density_kg_m3, 1.0, 1e-9);
  EXPECT_NEAR(e.at(5e4).pressure_Pa / sea.pressure_Pa, 1.0, 1e-9);
  const double constant = apogee_of(f, BurnProgram::kConstantQ, 368.5);
  f.atmosphere = std::make_shared<ExponentialAtmosphere>(sea, 1e15);
  EXPECT_NEAR(apogee_of(f, BurnProgram::kConstantQ, 368.5) / constant, 1.0, 1e-8);
}

TEST(Atmosphere, ExponentialFallsByEPerScaleHeight) {
  const AirState sea{300.0, kAtm, 1.2, 347.0};
  const ExponentialAtmosphere e(sea, 7200.0);
  EXPECT_NEAR(e.at(7200.0).density_kg_m3, 1.2 / std::exp(1.0), 1e-12);
  EXPECT_NEAR(e.at(14400.0).pressure_Pa, kAtm / std::exp(2.0), 1e-9);
  EXPECT_EQ(e.at(14400.0).temperature_K, 300.0);  // isothermal
  EXPECT_THROW(ExponentialAtmosphere(sea, -1.0), std::invalid_argument);
}

TEST(Thrust, PressureTermVanishesAtTheDesignPressure) {
  const double p_e = 0.3 * kAtm;
  const DesignExitNozzle n(kChamber, p_e);
  EXPECT_DOUBLE_EQ(n.exhaust_velocity(p_e), ideal_jet_velocity(kChamber, p_e));
  // Below the design pressure the thrust gains (p_e - p_a) / (rho_e v_e) per unit mass flow.
  const NozzleExit& e = n.exit();
  EXPECT_NEAR(n.exhaust_velocity(0.0) - n.exhaust_velocity(p_e),
              p_e / (e.density_kg_m3 * e.velocity_m_s), 1e-9);
  EXPECT_LT(n.exhaust_velocity(kAtm), n.exhaust_velocity(p_e));
  // Exit state: isentropic, T_e = T_c (p_e/p_c)^((g-1)/g), and v_e^2 = 2 cp (T_c - T_e).
  const double cp = 1.4 / 0.4 * 287.05;
  EXPECT_NEAR(e.velocity_m_s * e.velocity_m_s, 2.0 * cp * (2500.0 - e.temperature_K), 1e-6);
  // A nozzle designed for sea level and flown at sea level is the paper's jet.
  EXPECT_DOUBLE_EQ(DesignExitNozzle(kChamber, kAtm).exhaust_velocity(kAtm),
                   ideal_jet_velocity(kChamber, kAtm));
}

TEST(DragTable, ConstantTableReproducesConstantCd) {
  const MachTableDragCoefficient t({0.0, 5.0}, {0.9, 0.9});
  for (double M : {0.0, 0.5, 1.0, 4.99, 7.0}) {
    EXPECT_EQ(t.at(M), 0.9);
  }
  FlightModel f = paper_flight();
  const double constant = apogee_of(f, BurnProgram::kConstantFlow, 6.18);
  f.drag = std::make_shared<MachTableDragCoefficient>(std::vector<double>{0.0, 0.8, 1.2, 5.0},
                                                      std::vector<double>{0.9, 0.9, 0.9, 0.9});
  EXPECT_EQ(apogee_of(f, BurnProgram::kConstantFlow, 6.18), constant);
}

TEST(DragTable, LinearInsideClampedOutside) {
  const MachTableDragCoefficient t({0.5, 1.0, 2.0}, {0.3, 0.5, 0.4});
  EXPECT_DOUBLE_EQ(t.at(0.75), 0.4);
  EXPECT_DOUBLE_EQ(t.at(1.5), 0.45);
  EXPECT_DOUBLE_EQ(t.at(0.1), 0.3);  // clamped below
  EXPECT_DOUBLE_EQ(t.at(9.0), 0.4);  // clamped above
}

TEST(DragTable, KinksAreTheRowsWhereTheSlopeChanges) {
  // Interior rows where the two slopes differ, and the ends where the table's slope meets the
  // clamped (flat) outside; Mach 0 is never a kink (speeds are >= 0).
  using V = std::vector<double>;
  EXPECT_EQ(MachTableDragCoefficient({0, 0.8, 1.2, 3}, {0.3, 0.35, 0.6, 0.4}).kinks(),
            (V{0.8, 1.2, 3}));
  EXPECT_EQ(MachTableDragCoefficient({0, 1, 2}, {0.3, 0.4, 0.5}).kinks(), (V{2}));
  EXPECT_EQ(MachTableDragCoefficient({0.5, 1, 2}, {0.3, 0.3, 0.3}).kinks(), V{});
  EXPECT_EQ(MachTableDragCoefficient({0.5, 1}, {0.3, 0.4}).kinks(), (V{0.5, 1}));
  EXPECT_EQ(ConstantDragCoefficient(0.3).kinks(), V{});
}

TEST(DragTable, ValidationNamesTheRow) {
  std::size_t i = 99;
  bool in_mach = false;
  EXPECT_TRUE(mach_table_problem({0, 1, 1}, {1, 1, 1}, &i, &in_mach));
  EXPECT_EQ(i, 2u);
  EXPECT_TRUE(in_mach);
  EXPECT_TRUE(mach_table_problem({0, 1}, {1, -1}, &i, &in_mach));
  EXPECT_EQ(i, 1u);
  EXPECT_FALSE(in_mach);
  EXPECT_TRUE(mach_table_problem({0}, {1}));
  EXPECT_TRUE(mach_table_problem({0, 1}, {1, 1, 1}));
  EXPECT_TRUE(mach_table_problem({0, NAN}, {1, 1}));
  EXPECT_FALSE(mach_table_problem({0, 1}, {1, 1}));
  EXPECT_THROW(MachTableDragCoefficient({1, 0}, {1, 1}), std::invalid_argument);
}

TEST(FlightModel, PaperSpecGivesThePaperModelAtLaunch) {
  const Spec spec = Spec::paper_default({"vehicle.mass_ratio=4"});
  const CaseSpec& c = spec.at(0).spec;
  ASSERT_TRUE(c.is_paper_model());
  const PaperModel a = flight_model(c).at_launch();
  const PaperModel b = c.paper_model();
  EXPECT_EQ(a.m_o, b.m_o);
  EXPECT_EQ(a.m_r, b.m_r);
  EXPECT_EQ(a.v_j, b.v_j);
  EXPECT_NEAR(a.K, b.K, 1e-15);
  EXPECT_EQ(a.g, b.g);
}

}  // namespace
}  // namespace apogee
