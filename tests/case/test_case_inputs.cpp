// A case derived from its inputs without a spec (case_inputs.hpp): the masses, the air at launch,
// the jet velocity and g against the formulas written out here (the ideal-gas law, the ideal
// expansion of section 3.3, the design-exit nozzle's thrust term, Newton's gravity, the lowest
// layer of the U.S. Standard Atmosphere 1976) and the standard's sea-level table.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>

#include "apogee/case/case_inputs.hpp"
#include "apogee/core/units.hpp"

namespace apogee {
namespace {

constexpr double kAtm = units::kPascalPerAtmosphere;
constexpr double kG0 = units::kStandardGravity;
// The derivations here and in the library evaluate the same formulas in other orders: they
// differ by rounding alone, a few ulp (1e-16 relative each); 1e-13 relative leaves room for
// that and for nothing a change of physics would give.
constexpr double kRounding = 1e-13;

// The paper's case (section 3.3) with mass ratio 6, as its leaves give it.
CaseInputs paper_inputs() {
  CaseInputs in;
  in.dry_mass_kg = 200;
  in.mass_ratio = 6;
  in.diameter_m = 0.3;
  in.drag_coefficient = 0.9;
  in.chamber_temperature_K = 2500;
  in.chamber_pressure_atm = 100;
  in.gamma = 1.4;
  in.jet_gas_constant_J_kgK = 287.05;
  in.air_temperature_K = 300;
  in.air_pressure_atm = 1;
  in.air_gas_constant_J_kgK = 287.05;
  in.gravity_m_s2 = 9.80665;
  const SolverSettings solver;
  in.intervals = solver.intervals;
  in.phi_r = solver.correction.phi_r;
  in.c_a = solver.correction.c_a;
  in.xtol_rel = solver.search.xtol_rel;
  return in;
}

// Ideal expansion from (T_c, p_c) to p: v = sqrt(2 gamma / (gamma - 1) R T_c [1 - (p/p_c)^k]),
// k = (gamma - 1) / gamma.
double expanded(double T_c, double p_c, double gamma, double R, double p) {
  const double k = (gamma - 1.0) / gamma;
  return std::sqrt(2.0 * gamma / (gamma - 1.0) * R * T_c * (1.0 - std::pow(p / p_c, k)));
}

TEST(CaseInputs, ThePaperCaseFromItsLeaves) {
  const CaseSpec s = case_spec_from(paper_inputs(), ModelSpec{});
  EXPECT_EQ(s.dry_mass_kg, 200.0);
  EXPECT_EQ(s.launch_mass_kg, 1200.0);  // Eq. 29a, m_o = 6 m_r
  EXPECT_EQ(s.diameter_m, 0.3);
  EXPECT_EQ(s.drag_coefficient, 0.9);
  ASSERT_TRUE(s.air_pressure_Pa && s.air_temperature_K && s.chamber);
  EXPECT_EQ(*s.air_pressure_Pa, 101325.0);
  EXPECT_EQ(*s.air_temperature_K, 300.0);
  const double rho = 101325.0 / (287.05 * 300.0);  // p / (R T)
  EXPECT_NEAR(s.air_density_kg_m3, rho, kRounding * rho);
  EXPECT_EQ(s.chamber->pressure_Pa, 100.0 * 101325.0);
  EXPECT_EQ(s.chamber->gas_constant_J_kgK, 287.05);
  const double v_j = expanded(2500.0, 100.0 * kAtm, 1.4, 287.05, kAtm);
  EXPECT_NEAR(s.jet_velocity_m_s, v_j, kRounding * v_j);
  EXPECT_NEAR(s.jet_velocity_m_s, 1917.226, 5e-4);  // docs/theory/derivation.md §2, 7 digits
  EXPECT_EQ(s.gravity_m_s2, 9.80665);
  EXPECT_EQ(s.solver.intervals, SolverSettings{}.intervals);
  EXPECT_FALSE(s.max_thrust_to_weight || s.max_acceleration_g || s.max_dynamic_pressure_Pa);
  EXPECT_TRUE(s.is_paper_model());
}

TEST(CaseInputs, AlternativesOfTheLeaves) {
  CaseInputs in = paper_inputs();
  in.mass_ratio.reset();
  in.propellant_mass_kg = 1000;  // Eq. 29b
  in.chamber_pressure_atm.reset();
  in.chamber_pressure_Pa = 100.0 * kAtm;
  in.air_pressure_atm.reset();
  in.air_pressure_Pa = kAtm;
  in.jet_gas_constant_J_kgK.reset();
  in.molar_mass_kg_kmol = 22;
  const CaseSpec s = case_spec_from(in, ModelSpec{});
  EXPECT_EQ(s.launch_mass_kg, 1200.0);
  const double R = 8314.462618 / 22.0;  // R = R_u / M
  EXPECT_NEAR(s.chamber->gas_constant_J_kgK, R, kRounding * R);
  const double v_j = expanded(2500.0, 100.0 * kAtm, 1.4, R, kAtm);
  EXPECT_NEAR(s.jet_velocity_m_s, v_j, kRounding * v_j);

  in.isp_s = 250;  // c = Isp g0, no chamber state
  EXPECT_NEAR(case_spec_from(in, ModelSpec{}).jet_velocity_m_s, 250.0 * 9.80665,
              kRounding * 2452.0);
  in.isp_s.reset();
  in.jet_velocity_m_s = 1500;
  in.air_temperature_K.reset();
  in.air_density_kg_m3 = 1.1;
  const CaseSpec direct = case_spec_from(in, ModelSpec{});
  EXPECT_EQ(direct.jet_velocity_m_s, 1500.0);
  EXPECT_EQ(direct.air_density_kg_m3, 1.1);
  EXPECT_FALSE(direct.chamber || direct.air_temperature_K);
}

TEST(CaseInputs, DesignExitNozzleAddsItsPressureThrust) {
  CaseInputs in = paper_inputs();
  in.exit_pressure_atm = 0.5;
  const CaseSpec s = case_spec_from(in, ModelSpec{});
  ASSERT_TRUE(s.models.exit_pressure_Pa);
  EXPECT_EQ(*s.models.exit_pressure_Pa, 0.5 * 101325.0);
  // c = v_e + (p_e - p_a) / (rho_e v_e): expanded to p_e, T_e = T_c (p_e/p_c)^k,
  // rho_e = p_e / (R T_e).
  const double p_e = 0.5 * kAtm;
  const double v_e = expanded(2500.0, 100.0 * kAtm, 1.4, 287.05, p_e);
  const double T_e = 2500.0 * std::pow(p_e / (100.0 * kAtm), 0.4 / 1.4);
  const double c = v_e + (p_e - kAtm) / (p_e / (287.05 * T_e) * v_e);
  EXPECT_LT(c, v_e);  // over-expanded at sea level
  EXPECT_NEAR(s.jet_velocity_m_s, c, kRounding * c);
  EXPECT_FALSE(s.is_paper_model());
}

TEST(CaseInputs, StandardAirAndInverseSquareGravityAtTheLaunchSite) {
  CaseInputs in = paper_inputs();
  in.air_temperature_K.reset();
  in.air_pressure_atm.reset();
  in.air_gas_constant_J_kgK.reset();
  in.gravity_m_s2.reset();
  in.launch_altitude_m = 0;
  ModelSpec models;
  models.atmosphere = AtmosphereModel::kUs1976;
  models.gravity = GravityModel::kInverseSquare;
  const CaseSpec sea = case_spec_from(in, models);
  // The standard's sea level: 101325 Pa, 288.15 K, 1.2250 kg/m^3 (its table, 5 digits).
  EXPECT_NEAR(*sea.air_pressure_Pa, 101325.0, 1e-6);
  EXPECT_NEAR(*sea.air_temperature_K, 288.15, 1e-9);
  EXPECT_NEAR(sea.air_density_kg_m3, 1.2250, 5e-5);
  EXPECT_NEAR(sea.gravity_m_s2, kG0, kRounding * kG0);
  const double v_j = expanded(2500.0, 100.0 * kAtm, 1.4, 287.05, *sea.air_pressure_Pa);
  EXPECT_NEAR(sea.jet_velocity_m_s, v_j, kRounding * v_j);

  in.launch_altitude_m = 1500;
  in.planet_radius_m = 6.0e6;
  const CaseSpec high = case_spec_from(in, models);
  EXPECT_EQ(high.models.launch_altitude_m, 1500.0);
  // The standard's lowest layer at geopotential H = r_0 z / (r_0 + z): T = T_0 - L H and
  // p = p_0 (T_0 / T)^(-g_0 M_0 / (R* L)) (its Eqs. 18, 23, 33a), rho = p M_0 / (R* T).
  const double H = 6356766.0 * 1500.0 / (6356766.0 + 1500.0);
  const double T = 288.15 - 0.0065 * H;
  const double p = 101325.0 * std::pow(288.15 / T, -9.80665 * 28.9644e-3 / (8.31432 * 0.0065));
  EXPECT_NEAR(*high.air_temperature_K, T, kRounding * T);
  EXPECT_NEAR(*high.air_pressure_Pa, p, kRounding * p);
  EXPECT_NEAR(high.air_density_kg_m3, p * 28.9644e-3 / (8.31432 * T), kRounding);
  const double g = kG0 * (6.0e6 / (6.0e6 + 1500.0)) * (6.0e6 / (6.0e6 + 1500.0));  // Newton
  EXPECT_NEAR(high.gravity_m_s2, g, kRounding * g);
}

TEST(CaseInputs, CdTableAndMotor) {
  CaseInputs in = paper_inputs();
  ModelSpec models;
  models.cd_mach = {0.0, 1.0, 2.0};
  models.cd_table = {0.4, 0.8, 0.6};
  EXPECT_EQ(case_spec_from(in, models).drag_coefficient, 0.4);  // the table's Cd at Mach 0

  // A triangular thrust curve of 1000 N s on 0.5 kg of propellant, in a 1.5 kg motor.
  in.mass_ratio.reset();
  in.chamber_temperature_K.reset();
  in.chamber_pressure_atm.reset();
  in.gamma.reset();
  in.jet_gas_constant_J_kgK.reset();
  in.motor_propellant_mass_kg = 0.5;
  in.motor_mass_kg = 1.5;
  ModelSpec motor;
  motor.thrust_curve = std::make_shared<const ThrustCurve>(ThrustCurve({0, 1, 2}, {0, 1000, 0}));
  const CaseSpec s = case_spec_from(in, motor);
  ASSERT_TRUE(s.motor);
  EXPECT_EQ(s.launch_mass_kg, 201.5);  // the rocket and the loaded motor
  EXPECT_EQ(s.dry_mass_kg, 201.0);     // ... and the empty motor
  EXPECT_NEAR(s.jet_velocity_m_s, 1000.0 / 0.5, kRounding * 2000.0);  // c = I / m_p
}

TEST(CaseInputs, AMissingInputIsAnErrorNotAGuess) {
  CaseInputs in = paper_inputs();
  in.diameter_m.reset();
  EXPECT_THROW(case_spec_from(in, ModelSpec{}), std::bad_optional_access);
  in = paper_inputs();
  in.mass_ratio.reset();  // neither a mass ratio nor a propellant mass
  EXPECT_THROW(case_spec_from(in, ModelSpec{}), std::bad_optional_access);
}

}  // namespace
}  // namespace apogee
