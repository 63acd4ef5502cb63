#pragma once
// One validated case in SI units: what the spec reader (spec.hpp) hands to the solvers, and the
// flight model it stands for.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apogee/core/units.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/models/motor.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/models/plane_model.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/adaptive_flight.hpp"

namespace apogee {

//! Leaves and their values by dotted path (as --set writes them): a case's swept parameters,
//! a dispersion's sample.
using CaseParameters = std::vector<std::pair<std::string, double>>;

//! Models beyond the paper's (docs/reference/models.md); the defaults are the paper's.
enum class AtmosphereModel { kConstant, kExponential, kUs1976 };
enum class GravityModel { kConstant, kInverseSquare };

//! The models' choices and parameters. The member initializers are the spec's defaults of
//! their leaves (the reader reads them from here; spec_default() reports them).
//! How the optimal program is found (solver.optimal_method): from the necessary conditions
//! (solve_indirect, falling back to the direct method when they fail), by the direct method, or
//! both (the direct method as a check of the indirect optimum).
enum class OptimalMethod { kIndirect, kDirect, kBoth };

struct ModelSpec {
  AtmosphereModel atmosphere = AtmosphereModel::kConstant;
  double scale_height_m = 7200.0;  //!< exponential: H (atmosphere.scale_height_m)
  double launch_altitude_m = 0.0;  //!< us1976: launch site's geometric altitude
  GravityModel gravity = GravityModel::kConstant;
  double surface_gravity_m_s2 = units::kStandardGravity;  //!< inverse_square: g_s
  double planet_radius_m = 6371000.0;      //!< inverse_square: R, the mean Earth radius (IUGG)
  std::optional<double> exit_pressure_Pa;  //!< nozzle of fixed design exit pressure
  std::vector<double> cd_mach, cd_table;   //!< Cd(Mach) table; empty: constant Cd
  double rtol = AdaptiveSettings{}.rtol;   //!< adaptive integrator, relative (solver.rtol)
  double atol = AdaptiveSettings{}.atol;   //!< adaptive integrator, absolute, SI (solver.atol_m)
  OptimalMethod optimal_method = OptimalMethod::kIndirect;  //!< solver.optimal_method
  //! The motor file's curve (engine.thrust_curve); empty: no motor. Its masses are leaves
  //! (engine.propellant_mass_kg, engine.motor_mass_kg; from a .eng file's header).
  std::shared_ptr<const ThrustCurve> thrust_curve;
  std::string motor_name;  //!< the RASP designation or the CSV file's name
  std::string motor_file;  //!< the file read, as messages name it
  //! The motor's size from a .eng header (a CSV motor's are leaves: engine.motor_diameter_m, ...)
  std::optional<double> motor_diameter_m, motor_length_m;
  //! The spec has a "launch" or "wind" section: its outputs carry the launch plane's fields
  //! (every case, those flown straight up in calm air too).
  bool plane = false;
  //! A wind table (wind.altitude_m with wind.speed_m_s lists); empty: wind.speed_m_s a number.
  std::vector<double> wind_altitude_m, wind_table_m_s;
};

//! The launch and the flight in the launch plane (docs/theory/plane.md): the defaults fly
//! straight up in calm air, the vertical model of every other page.
struct LaunchSpec {
  double elevation_deg = 90.0;  //!< launch.elevation_deg, in (0, 90]
  double rail_length_m = 0.0;   //!< launch.rail_length_m, >= 0
  Wind wind;                    //!< wind.speed_m_s (a constant or with wind.altitude_m a table)
  //! The four vehicle.* stability keys and the propellant's k^2; absent: the point mass.
  std::optional<PitchStability> stability;
  //! True when the flight is not straight up in calm air: the plane is flown.
  bool in_plane() const { return elevation_deg != 90.0 || rail_length_m > 0.0 || !wind.calm(); }
};

//! The spec's defaults of the paper model's leaves that no solver or model struct holds
//! (docs/reference/spec.md); the others are SolverSettings' and ModelSpec's.
struct PaperDefaults {
  double gamma = 1.4;                                      //!< engine.gamma, with the chamber state
  double jet_gas_constant_J_kgK = units::kAirGasConstant;  //!< engine.gas_constant_J_kgK
  //! atmosphere.gas_constant_J_kgK, with the air's temperature
  double air_gas_constant_J_kgK = units::kAirGasConstant;
  double gravity_m_s2 = units::kStandardGravity;  //!< gravity_m_s2, without a gravity section
};

//! One case of a spec, in SI units, after validation.
struct CaseSpec {
  double dry_mass_kg = 0;
  double launch_mass_kg = 0;
  double diameter_m = 0;
  double drag_coefficient = 0;
  std::optional<ChamberState> chamber;  //!< absent when the jet velocity is given directly
  //! The motor (engine.thrust_curve): dry_mass_kg and launch_mass_kg then hold its empty and
  //! loaded masses, jet_velocity_m_s its c. Empty: no motor.
  std::optional<Motor> motor;
  double jet_velocity_m_s = 0;  //!< given, or ideal expansion of the chamber to p_a
  std::optional<double> air_pressure_Pa;
  std::optional<double> air_temperature_K;
  double air_density_kg_m3 = 0;
  double gravity_m_s2 = 0;
  SolverSettings solver;
  //! Bound on the thrust of every strategy as a multiple of the launch weight m_o g
  //! (engine.max_thrust_to_weight, > 1); empty: unbounded (impulses allowed).
  std::optional<double> max_thrust_to_weight;
  //! Limits on the flight (vehicle.max_acceleration_g in g0, vehicle.max_dynamic_pressure_Pa):
  //! every strategy's optimum keeps within them (flight_limits.hpp); empty: none.
  std::optional<double> max_acceleration_g, max_dynamic_pressure_Pa;
  //! The thrust bound in newtons, max_thrust_to_weight m_o g; empty when unbounded, and when
  //! above 1 / solver.rtol launch weights: such a bound binds only an impulse, whose boost at it
  //! lasts under rtol of the flight's time scale (none the solvers resolve: 1e300 weights
  //! overflowed the boost), as an acceleration limit that high (flight_limits).
  std::optional<double> max_thrust_N() const {
    if (max_thrust_to_weight && !(*max_thrust_to_weight * models.rtol > 1.0)) {
      return *max_thrust_to_weight * launch_mass_kg * gravity_m_s2;
    }
    return std::nullopt;
  }
  //! The models; for models other than the paper's, air_*, gravity_m_s2 and jet_velocity_m_s
  //! hold their values at launch and drag_coefficient the Cd at Mach 0, each evaluated by the
  //! model class flight_model() flies (one derivation: FlightModel::at_launch() agrees).
  ModelSpec models;
  LaunchSpec launch;

  //! True when every model is the paper's (constant air, gravity, jet velocity and Cd): the
  //! paper's solvers apply and the output is the paper model's.
  bool is_paper_model() const;
  double propellant_mass_kg() const { return launch_mass_kg - dry_mass_kg; }
  //! The launch site's altitude above sea level (m; atmosphere.launch_altitude_m of U.S. 1976,
  //! else 0): the results' altitudes are above the site.
  double launch_altitude_m() const {
    return models.atmosphere == AtmosphereModel::kUs1976 ? models.launch_altitude_m : 0.0;
  }
  double drag_constant_kg_m() const;
  PaperModel paper_model() const;
};

//! The models of a case, built from its spec. @throw std::invalid_argument on a bad parameter
//! (the spec reader rejects those first, with the pointer).
FlightModel flight_model(const CaseSpec& spec);
//! The flight in the launch plane of a case (spec.launch.in_plane()).
PlaneModel plane_model(const CaseSpec& spec);

}  // namespace apogee
