#pragma once
// The rocket spec: a JSON document (README "The rocket spec"), validated against a schema,
// standing for the cartesian product of the values of its swept leaves.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/nozzle.hpp"
#include "apogee/optimum.hpp"
#include "apogee/paper_model.hpp"
#include "apogee/units.hpp"

namespace apogee {

//! Models beyond the paper's (README "Beyond constant air"); the defaults are the paper's.
enum class AtmosphereModel { kConstant, kExponential, kUs1976 };
enum class GravityModel { kConstant, kInverseSquare };

//! The models' choices and parameters. The member initializers are the spec's defaults of
//! their leaves (the reader reads them from here; spec_default() reports them).
struct ModelSpec {
  AtmosphereModel atmosphere = AtmosphereModel::kConstant;
  double scale_height_m = 7200.0;  //!< exponential: H (atmosphere.scale_height_m)
  double launch_altitude_m = 0.0;  //!< us1976: launch site's geometric altitude
  GravityModel gravity = GravityModel::kConstant;
  double surface_gravity_m_s2 = units::kStandardGravity;  //!< inverse_square: g_s
  double planet_radius_m = 6371000.0;  //!< inverse_square: R, the mean Earth radius (IUGG)
  std::optional<double> exit_pressure_Pa;  //!< nozzle of fixed design exit pressure
  std::vector<double> cd_mach, cd_table;   //!< Cd(Mach) table; empty: constant Cd
  double rtol = 1e-10;  //!< adaptive integrator, relative tolerance (solver.rtol)
  double atol = 1e-8;   //!< adaptive integrator, absolute tolerance, SI state (solver.atol_m)
};

//! The spec's defaults of the paper model's leaves that no solver or model struct holds
//! (README "The rocket spec"); the others are SolverSettings' and ModelSpec's.
struct PaperDefaults {
  double gamma = 1.4;  //!< engine.gamma, with the chamber state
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
  double jet_velocity_m_s = 0;          //!< given, or ideal expansion of the chamber to p_a
  std::optional<double> air_pressure_Pa;
  std::optional<double> air_temperature_K;
  double air_density_kg_m3 = 0;
  double gravity_m_s2 = 0;
  SolverSettings solver;
  //! Bound on the thrust of the optimal program as a multiple of the launch weight
  //! m_o g (engine.max_thrust_to_weight, > 1); empty: unbounded (impulses allowed).
  std::optional<double> max_thrust_to_weight;
  //! The thrust bound in newtons, max_thrust_to_weight m_o g; empty when unbounded.
  std::optional<double> max_thrust_N() const {
    if (max_thrust_to_weight) {
      return *max_thrust_to_weight * launch_mass_kg * gravity_m_s2;
    }
    return std::nullopt;
  }
  //! The models; for models other than the paper's, air_*, gravity_m_s2 and jet_velocity_m_s
  //! hold their values at launch and drag_coefficient the Cd at Mach 0, each evaluated by the
  //! model class flight_model() flies (one derivation: FlightModel::at_launch() agrees).
  ModelSpec models;

  //! True when every model is the paper's (constant air, gravity, jet velocity and Cd): the
  //! paper's solvers apply and the output is the paper model's.
  bool is_paper_model() const;
  double propellant_mass_kg() const { return launch_mass_kg - dry_mass_kg; }
  double drag_constant_kg_m() const;
  PaperModel paper_model() const;
};

//! A swept leaf: its dotted path (as --set writes it) and the value of one case.
using CaseParameters = std::vector<std::pair<std::string, double>>;

//! One case: its index in the sweep, its swept parameters and its inputs.
struct Case {
  std::size_t index = 0;
  CaseParameters parameters;
  CaseSpec spec;
};

//! A validated spec. Cases are numbered 0..case_count()-1 in a stable order: the cartesian
//! product of the swept leaves taken in schema order (the order of README's schema table), the
//! first swept leaf varying slowest, each leaf's values in the order written.
class Spec {
 public:
  //! Reads and validates a spec file; "-" reads standard input, named kStandardInputName
  //! (input_file.hpp) in messages and source(). At most kMaxSpecFileBytes are read.
  //! `removals` (--unset PATH: a leaf, a section or "description") are removed first, then
  //! `overrides` (--set PATH=VALUE; PATH=null removes the key) applied in order.
  //! @throw SpecError naming the file and the pointer, or the --unset/--set at fault (a key to
  //! remove that the spec does not hold).
  static Spec from_file(const std::string& path, const std::vector<std::string>& overrides = {},
                        const std::vector<std::string>& removals = {});
  //! Validates a spec given as text; `source` names it in messages.
  static Spec from_text(const std::string& text, const std::string& source,
                        const std::vector<std::string>& overrides = {},
                        const std::vector<std::string>& removals = {});
  //! The embedded default: the paper's case (section 3.3), identical to configs/paper.json.
  static Spec paper_default(const std::vector<std::string>& overrides = {},
                            const std::vector<std::string>& removals = {});
  //! The text of the embedded default.
  static const char* paper_default_text();

  std::size_t case_count() const;
  //! The case with number `index` (0-based). Cheap: no case list is stored.
  Case at(std::size_t index) const;
  //! Dotted paths of the swept leaves, in sweep order.
  std::vector<std::string> swept_paths() const;
  const std::string& source() const { return source_; }
  //! The spec after --set overrides and defaults, as a JSON document (for the output's meta).
  const nlohmann::ordered_json& resolved() const { return resolved_; }

  struct Leaf {
    std::string path;     //!< dotted path, e.g. "vehicle.mass_ratio"
    std::string pointer;  //!< JSON pointer, e.g. "/vehicle/mass_ratio"
    std::string source;   //!< file name or the --set assignment that gave it
    std::vector<double> values;
    std::string text;  //!< for string leaves (model names)
  };

 private:
  Spec() = default;  // NOLINT(bugprone-exception-escape): members only allocate on use
  static Spec build(nlohmann::ordered_json doc, const std::string& source,
                    const std::vector<std::string>& overrides,
                    const std::vector<std::string>& removals);
  void check_cases() const;
  const Leaf* find(const std::string& path) const;

  std::string source_;
  std::vector<Leaf> leaves_;        // every numeric leaf present (given or defaulted)
  std::vector<std::size_t> swept_;  // indices into leaves_ of leaves with > 1 value
  ModelSpec models_;                // model choices and tables (not swept)
  nlohmann::ordered_json resolved_;
};

//! Upper limit on the values of one list or range: spec leaves, --set and the CLI's ranges.
inline constexpr std::size_t kMaxValuesPerLeaf = 10'000'000;

//! What makes FROM:TO:STEP no range.
enum class RangeProblem {
  kStepNotPositive,  //!< STEP > 0 fails
  kToBelowFrom,      //!< TO >= FROM fails
  kTooManyValues,    //!< (TO - FROM) / STEP < kMaxValuesPerLeaf fails
};
//! Why FROM:TO:STEP is not a range, or empty when it is one.
std::optional<RangeProblem> range_problem(double from, double to, double step);
//! The one range expander (spec ranges {"from", "to", "step"}, --set PATH=FROM:TO:STEP and the
//! CLI's FROM:TO:STEP options): FROM + i STEP, i = 0, 1, ... (not accumulated), TO included
//! when within 1e-9 steps; at most kMaxValuesPerLeaf values. Each value is the decimal grid
//! value: when FROM and STEP are short decimals (their shortest forms; the whole numbers of
//! FROM + i STEP in units of their last decimal within 2^53), the double nearest to the decimal
//! FROM + i STEP (0.1:0.4:0.1 gives 0.1, 0.2, 0.3, 0.4); otherwise FROM + i STEP in doubles.
//! @throw std::invalid_argument when range_problem() is not empty.
std::vector<double> expand_range(double from, double to, double step);

//! The default of a numeric leaf given by its dotted path ("solver.intervals"), read from the
//! struct it belongs to (SolverSettings, ModelSpec, PaperDefaults); empty when the leaf has
//! none. Some defaults apply only with their model (README "The rocket spec").
std::optional<double> spec_default(const std::string& path);
//! Deepest nesting a spec may have.
inline constexpr int kMaxSpecDepth = 16;

//! Parses JSON text, rejecting duplicate keys and nesting deeper than kMaxSpecDepth.
//! @throw SpecError naming `source`, the line and column (syntax) or the pointer (duplicates).
nlohmann::ordered_json parse_json_strict(const std::string& text, const std::string& source);

//! The valid name nearest to `name` by edit distance, or "" when none is close.
std::string closest_name(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace apogee
